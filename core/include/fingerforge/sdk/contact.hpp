// Contacts as core hands them to an engine (C++17; part of the engine API). Core owns all
// contact geometry: every solid carries a signed distance field and surface samples
// (solid_field.hpp), and per step a ContactQuery turns the bodies' poses into contact points.
// An engine asks for them (Bullet once per step, ODE once per step and tracked between
// refreshes, Simbody at every force evaluation of its integrator, tracked) and only integrates
// dynamics, so a slope, a thin wall or an imprint rim means the same thing on every engine.
//
// Units SI. Frames: W world.
#pragma once
#include <memory>
#include <vector>

#include "fingerforge/sdk/pose.hpp"

namespace ff {

/// One point of contact between bodies a and b (body ids; b = −1 is the ground plane).
struct ContactPoint {
  int body_a = -1, body_b = -1;
  Vec3 p_W = Vec3::Zero();   ///< midway between the two surfaces
  Vec3 n_W = Vec3::UnitZ();  ///< unit normal, pointing from b into a (the way b pushes a)
  double depth_m = 0;        ///< penetration along n_W, > 0
  double area_m2 = 0;        ///< surface area this point stands for (compliant contact models)
  /// Which surface sample made the point (which side of the pair, and its index), the same
  /// from step to step while that sample stays in contact: engines that keep state per contact
  /// (a friction anchor) key it on (body_a, body_b, feature).
  long long feature = -1;
};

/// A contact generator for one world: not thread-safe, one per world; reusable step after step
/// (it keeps its scratch, so a step allocates nothing once it has grown).
class ContactQuery {
 public:
  virtual ~ContactQuery() = default;
  /// The contacts of every pair of bodies that may touch, bodies at X_WB (index = body id), in a
  /// fixed order (ground pairs by body, then pairs (i < j) by i, then j). `manifold`: each
  /// pair's points reduced to a few that keep the deepest point and the extent of its patch
  /// (for constraint solvers); otherwise every surface sample in contact, with its area.
  virtual void find(const std::vector<Pose>& X_WB, bool manifold, std::vector<ContactPoint>& out) = 0;
  /// As find(), for an engine that asks many times within a step (Simbody's integrator
  /// evaluates its forces at every trial state): a pair whose two bodies have moved less than
  /// `tolerance_m` relative to each other since the pair was last found keeps those points,
  /// carried with the bodies — each point fixed to both bodies, its normal to the body whose
  /// field it was found in, its depth changed by the bodies' approach along the normal (exact
  /// for flat contacts; a point drawn apart is dropped). A sample that was outside cannot have
  /// come deeper than about tolerance_m in the meantime. tolerance_m = 0 is find().
  virtual void find_tracked(const std::vector<Pose>& X_WB, bool manifold, double tolerance_m, std::vector<ContactPoint>& out) = 0;
};

/// The contact geometry of one world's bodies, compiled once, shared by the worlds built
/// from it (read-only).
class ContactModel {
 public:
  virtual ~ContactModel() = default;
  virtual std::unique_ptr<ContactQuery> make_query() const = 0;
};

}  // namespace ff
