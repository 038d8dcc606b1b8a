// The contact model core builds for every world: each body's SolidField, and per step the
// samples of each body inside another's field (see solid_field.hpp and sdk/contact.hpp).
#pragma once
#include <cstddef>
#include <memory>
#include <vector>

#include "fingerforge/sdk/contact.hpp"
#include "fingerforge/sdk/engine.hpp"
#include "fingerforge/solid_field.hpp"

namespace ff {

struct ContactBody {
  std::shared_ptr<const SolidField> field;  ///< null: the body touches nothing
  BodyRole role = BodyRole::Object;
  bool moving = true;  ///< dynamic or kinematic; two bodies that do not move are never tested
};

/// Which pairs are tested: every pair of bodies with fields of which at least one moves, but
/// not a finger and the gripper base it slides on; and every moving body against the ground
/// plane z = ground_z_m when there is one. `points_per_pair` bounds a manifold's points.
std::shared_ptr<const ContactModel> make_field_contact_model(std::vector<ContactBody> bodies, bool ground_plane,
                                                             double ground_z_m, int points_per_pair);

/// How many of a field contact model's pair finds were taken from its first-find cache: a
/// query's first find of a pair whose bodies stand exactly where another query of the same
/// model first found them (every grasp's part in its fixture) copies that find instead of
/// walking both bodies' samples again; the numbers are the same. For tests; 0 for any other
/// model.
std::size_t first_finds_taken(const ContactModel& model);

/// The contact model of a hand-built world (tests, analytic checks): body i gets fields[i]
/// (null: it touches nothing), its role and whether it moves from desc.bodies[i].
std::shared_ptr<const ContactModel> contact_model_for(const ModelDesc& desc, const std::vector<std::shared_ptr<const SolidField>>& fields,
                                                      bool ground_plane = false, double ground_z_m = 0, int points_per_pair = 8);

}  // namespace ff
