// One ODE world of a compiled model: the bodies, the gripper's sliders and the contact joints
// of each step. Its parts, one file each:
//   world.cpp            the binding: bodies, sliders and motor, the step, contact joints, forces
//   coulomb.cpp          Coulomb's law checked after each solve, the step solved again until it
//                        holds; each point's bound warm-started from last step's (point_memory.hpp)
//   friction_guess.cpp   the first solve's friction guessed from last step's, and checked
//   friction_patches.cpp friction per patch of points (`friction_patch_deg`, off by default)
//   sleep.cpp            bodies that stay still are not solved again (`sleep_steps`)
// Contacts come from core (sdk/contact.hpp); this engine integrates dynamics and never decides
// a grasp's outcome.
#pragma once
#include <ode/ode.h>

#include <array>
#include <memory>
#include <vector>

#include "binding.hpp"
#include "fingerforge/sdk/engine.hpp"
#include "fingerforge/sdk/engine_settings.hpp"
#include "friction_box.hpp"
#include "friction_guess.hpp"
#include "friction_patch.hpp"
#include "point_memory.hpp"
#include "settings.hpp"

namespace ff::ode {

class OdeWorld;
using OdeModel = SettingsModel<Settings, OdeWorld>;  // the settings parsed once, for every world

class OdeWorld final : public World {
 public:
  explicit OdeWorld(std::shared_ptr<const OdeModel> model);
  ~OdeWorld() override;

  void reset(const std::vector<Pose>& X_WB) override;
  void set_base_velocity(const Vec3& v, const Vec3& w) override;
  void set_finger_motor(double speed, double force) override;
  void set_finger_position(double q) override;
  void set_body_pose(int id, const Pose& X_WB) override;
  void step() override;
  BodyState body_state(int id) const override;
  double finger_position(int side) const override;
  const std::vector<Contact>& contacts() const override { return contacts_; }

 private:
  // --- the binding (world.cpp)
  void add_body(int id, const BodyDesc& bd);
  void add_gripper();
  void drive_fingers();
  void collide();
  void solve();
  void back_to_start();
  void add_joint(const ContactPoint& p, std::size_t i);
  // A pressed point's rows: ODE distance joints kLever_m long (add_pressed_rows).
  static constexpr double kLever_m = 0.1;
  // Row r of pressed point i (0: the normal, 1 and 2: its friction axes) is one of its joints;
  // a fixed friction axis has none (its force is applied).
  bool has_pressed_row(std::size_t i, int r) const { return r == 0 || guess_[i][r - 1] == kFree; }
  void add_pressed_rows(const ContactPoint& p, std::size_t i, dBodyID b1, dBodyID b2);
  Vec3 pressed_force_on_first(std::size_t i) const;
  void read_forces();
  Vec3 linear_velocity(int id) const;  // of its centre of mass
  Vec3 angular_velocity(int id) const;
  Vec3 point_velocity(int id, const Vec3& p_W) const;
  void save_state() { save_bodies(bodies_, saved_); }
  void restore_state() { restore_bodies(bodies_, saved_); }

  // --- Coulomb's law and the warm start (coulomb.cpp)
  static constexpr double kTol = 0.1, kTolAbs_N = 1e-3;
  static constexpr double kTolArm_m = 1e-3;  // the torsion's absolute tolerance: kTolAbs_N at 1 mm
  bool coulomb_holds();
  Vec3 tangential_velocity(int a, int b, const Vec3& p_W, const Vec3& n_W) const;
  Vec3 slip_velocity(const ContactPoint& p) const { return tangential_velocity(p.body_a, p.body_b, p.p_W, p.n_W); }
  Vec3 row_velocity(const ContactPoint& p) const;
  void aim_point(std::size_t i, const Vec3& slip) { dir1_[i] = friction_axis(dir1_[i], slip, points_[i].n_W); }
  static constexpr double kCheckTol_m_s = 1e-8, kCheckArm_m = 0.1;
  void check_guess();
  static constexpr double kMatch_m = 0.0003;
  void warm_bounds();
  // A point of this step's manifold in the frame of its body a (the world for the ground plane),
  // at the poses the manifold was found for: where last step's points are matched.
  Vec3 point_in_a(const ContactPoint& p) const { return p.body_a < 0 ? p.p_W : Vec3(X_WB_[p.body_a].inverse() * p.p_W); }
  void remember_bounds();
  Remembered remembered(std::size_t i) const;

  // --- the friction guess (friction_guess.cpp)
  static constexpr double kInside = 0.8, kAtBound = 0.999;  // of last step's bound
  static constexpr double kPressed_N = 1e-3;
  static constexpr int kMaxWrongGuesses = 2;  // wrong guesses in a pass, after which every axis of it is bounded
  Vec3 axis(std::size_t i, int k) const { return k == 0 ? dir1_[i] : Vec3(points_[i].n_W.cross(dir1_[i])); }
  void guess_friction();
  void guess_again();
  void guess_point(std::size_t i, const Remembered& r);
  void clear_guesses();
  Vec3 fixed_friction(std::size_t i) const;
  void apply_fixed_friction(std::size_t i, dBodyID a, dBodyID b);
  bool guess_failed(int& wrong_guesses);

  // --- friction patches (friction_patches.cpp)
  static constexpr int kOwn = -1, kNoFriction = -2;  // a point's role_: friction of its own, or its patch's
  static constexpr double kInertCfm = 1e3;
  void plan_friction();
  Vec3 across(const Patch& k, std::size_t j) const;
  double arm(const Patch& k, std::size_t j) const { return across(k, j).norm(); }
  void set_capacity(Patch& k);
  bool aim(Patch& k);
  void add_patch_joints(std::size_t i);
  void read_patch_forces();
  bool patch_holds(std::size_t i);

  // --- sleep (sleep.cpp)
  bool asleep(int id) const { return id >= 0 && static_cast<std::size_t>(id) < asleep_.size() && asleep_[static_cast<std::size_t>(id)]; }
  void wake(int id);
  bool dynamic(std::size_t i) const { return bodies_[i] && !dBodyIsKinematic(bodies_[i]); }
  // Body id can move: a dynamic one awake, or the kinematic gripper (not the ground, a static body
  // or a body asleep).
  bool moves(int id) const { return id >= 0 && bodies_[id] && !asleep(id); }
  void wake_touched();
  void fall_asleep();
  static constexpr double kSameVelocity_m_s = 1e-9;  // a change of the hand's velocity below this is rounding
  void fall_asleep_carried();
  bool still_at(std::size_t i, const Vec3& v_W) const;
  bool hand_turns() const { return angular_velocity(desc_.base) != Vec3::Zero(); }
  // A point between a body that moves and one that does not.
  bool touches_still(const ContactPoint& p) const { return moves(p.body_a) != moves(p.body_b); }
  bool carry_asleep();
  void wake_carried();
  const AsleepPoint* asleep_point(const ContactPoint& p) const;

  std::shared_ptr<const OdeModel> model_;
  const ModelDesc& desc_;
  const Settings& set_;
  std::vector<Pose> X_W0_;  // the poses of the last reset (the static bodies' until the next)
  dWorldID world_;
  dThreadingImplementationID threading_;
  std::unique_ptr<ContactQuery> query_;
  dJointGroupID contact_group_;
  std::vector<dBodyID> bodies_;
  std::vector<Vec3> com_;
  dJointID slider_[2] = {nullptr, nullptr};
  double q0_[2] = {0, 0};
  Vec3 axis_W_ = Vec3::UnitX();
  double motor_speed_ = 0, motor_force_ = 0;
  std::vector<Contact> contacts_;
  std::vector<dJointFeedback> feedback_;  // one per contact; ODE writes into them during the step
  std::vector<bool> reversed_;
  std::vector<bool> jointed_;    // the point became a joint (one of its bodies moves)
  std::vector<double> bound_N_;  // per point: friction force bound, < 0 for ODE's own pyramid
  std::vector<double> solved_bound_N_;  // per point: the bound of the solve last taken
  std::vector<int> match_;              // per point: last step's point it continues (last_), or -1
  std::vector<std::array<signed char, 2>> guess_;  // per point and friction axis: guess_friction's
  std::vector<char> pressed_;                      // per point: guessed pressed (add_pressed_rows)
  std::vector<dJointFeedback> pressed_fb_;         // per point: its pressed rows' (normal, axis 1, axis 2)
  std::vector<SavedBody> saved_;
  std::vector<Patch> patches_;
  std::vector<std::size_t> members_;      // the patches' points, patch after patch
  std::vector<int> role_;                 // per point: kOwn (friction of its own) or kNoFriction (a patch's)
  std::vector<char> used_;                // plan_friction's scratch
  std::vector<Vec3> dir1_;                // per point: its friction box's first axis
  std::vector<double> raw_fn_;            // per point: its solved normal force (before the patch's share)
  std::vector<dJointFeedback> patch_fb_;  // per patch: its friction joint's, its torsion motor's
  std::vector<Remembered> last_;  // last step's points and normal forces
  bool world_asleep_ = false;             // sleep: every body still, steps are skipped
  bool carried_asleep_ = false;           // sleep: every body still relative to the hand, carried along
  unsigned carried_still_ = 0;            // steps the world has been still relative to the moving hand
  std::vector<AsleepPoint> carried_points_;  // the contacts it fell asleep with, and their forces
  std::vector<unsigned> still_;           // per body: steps it has been still for
  std::vector<char> asleep_;              // per body: asleep (disabled in ODE)
  std::vector<AsleepPoint> asleep_points_;
  // scratch of collide(), kept so that a step allocates nothing
  std::vector<Pose> X_WB_;
  std::vector<ContactPoint> points_;
};

}  // namespace ff::ode
