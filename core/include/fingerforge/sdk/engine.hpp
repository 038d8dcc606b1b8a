// The physics-engine interface (C++17; engine plugins implement it). An engine compiles an
// engine-neutral description — bodies, the gripper's joints and drives, core's contact model and
// the engine settings — once into a Model (immutable, shared by threads: MuJoCo's mjModel), makes
// Worlds from it (a world per thread: mjData) and steps them; a world is started over with
// reset() for the next grasp. It reports poses, joint positions and the contacts with the
// forces it applied. It has no collision code of its own: every contact comes from core's
// ContactQuery (contact.hpp), so engines differ only in their dynamics. It never decides
// whether a grasp succeeded: core's GraspProtocol does that.
//
// Units SI. Frames: W world (z up), B a body's frame. Gravity along −z_W.
//
// Part of the plugin SDK. FF_SDK_ENGINE_VERSION is the version of this interface and of the
// types it carries (contact.hpp, pose.hpp); the loader refuses an engine plugin built against
// another one, and tests/unit/sdk_digest_test.cpp fails when these headers change without it.
#pragma once
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "fingerforge/sdk/contact.hpp"
#include "fingerforge/sdk/plugin.hpp"
#include "fingerforge/sdk/pose.hpp"

#define FF_SDK_ENGINE_VERSION 2u

namespace ff {

enum class BodyRole { Fixture, Object, GripperBase, FingerLeft, FingerRight };
inline const char* to_string(BodyRole r) {
  switch (r) {
    case BodyRole::Fixture: return "fixture";
    case BodyRole::Object: return "object";
    case BodyRole::GripperBase: return "gripper-base";
    case BodyRole::FingerLeft: return "finger-left";
    case BodyRole::FingerRight: return "finger-right";
  }
  return "?";
}

struct BodyDesc {
  std::string name;
  BodyRole role = BodyRole::Object;
  bool dynamic = true;  ///< false: static (fixture) or kinematic (gripper base)
  double mass_kg = 0;
  Vec3 p_BBcm = Vec3::Zero();  ///< centre of mass in the body frame
  Mat3 I_Bcm = Mat3::Identity();  ///< inertia about the centre of mass, body axes
  Pose X_WB = Pose::Identity();  ///< initial pose
};

/// Coulomb friction per pair of roles; restitution for all.
struct ContactMaterial {
  double mu_finger_object = 0.4;
  double mu_object_fixture = 0.4;
  double mu_other = 0.4;
  double restitution = 0.0;
  double mu(BodyRole a, BodyRole b) const {
    auto is_finger = [](BodyRole r) { return r == BodyRole::FingerLeft || r == BodyRole::FingerRight; };
    if ((is_finger(a) && b == BodyRole::Object) || (is_finger(b) && a == BodyRole::Object)) return mu_finger_object;
    if ((a == BodyRole::Object && b == BodyRole::Fixture) || (b == BodyRole::Object && a == BodyRole::Fixture))
      return mu_object_fixture;
    return mu_other;
  }
};

/// What Engine::compile() compiles. The bodies' poses X_WB are the model's initial poses: those
/// of a world that make_world() made; reset() gives a world other ones.
struct ModelDesc {
  std::vector<BodyDesc> bodies;  ///< index = body id in every report
  double time_step_s = 0.001;
  Vec3 gravity_W = Vec3(0, 0, -9.81);
  ContactMaterial material;
  /// Core's contact geometry of these bodies (null: nothing touches); each world makes its own
  /// ContactQuery from it.
  std::shared_ptr<const ContactModel> contact_model;
  /// The gripper: a kinematic base and two fingers on prismatic joints along closing_axis_B
  /// (the left finger closes along +axis, the right along −axis), joint q ∈ [0, travel_m]
  /// measured from open, coupled so that q_left = q_right (one closing degree of freedom).
  int base = -1, finger_left = -1, finger_right = -1;
  Vec3 closing_axis_B = Vec3::UnitX();
  double travel_m = 0.01;
  /// String-keyed engine settings from the scenario (engine.settings) and --engine-set.
  std::map<std::string, std::string> settings;

  /// The bodies' initial poses, by id: what a new world starts from.
  std::vector<Pose> initial_poses() const {
    std::vector<Pose> X_WB;
    for (const BodyDesc& b : bodies) X_WB.push_back(b.X_WB);
    return X_WB;
  }
  /// For World::reset: throws std::invalid_argument unless X_WB has a pose for every body.
  void check_poses(const std::vector<Pose>& X_WB) const {
    if (X_WB.size() != bodies.size())
      throw std::invalid_argument("reset: " + std::to_string(X_WB.size()) + " poses for " + std::to_string(bodies.size()) + " bodies");
  }
  /// Coulomb μ of a contact between two body ids of core's contacts (−1, the ground plane,
  /// counts as a fixture).
  double mu_between(int body_a, int body_b) const {
    auto role = [this](int id) { return id < 0 ? BodyRole::Fixture : bodies[id].role; };
    return material.mu(role(body_a), role(body_b));
  }
};

struct BodyState {
  Pose X_WB = Pose::Identity();
  Vec3 v_WB = Vec3::Zero();  ///< linear velocity of the body origin
  Vec3 w_WB = Vec3::Zero();  ///< angular velocity
};

struct Contact {
  int body_a = -1, body_b = -1;  ///< body ids; -1 is the ground plane
  Vec3 p_W = Vec3::Zero();       ///< contact point
  Vec3 n_W = Vec3::UnitZ();      ///< unit normal, pointing from b into a
  double depth_m = 0;            ///< penetration
  Vec3 f_a_W = Vec3::Zero();     ///< force on a from b (last step)
};

class World {
 public:
  virtual ~World() = default;
  /// The base's velocity (twist at its origin) from now on; the base is kinematic.
  virtual void set_base_velocity(const Vec3& v_W, const Vec3& w_W) = 0;
  /// Drives the coupled fingers: target closing speed per finger (≥ 0 closes, < 0 opens),
  /// capped by force_limit_N per finger (a velocity-controlled motor).
  virtual void set_finger_motor(double speed_m_s, double force_limit_N) = 0;
  /// Puts the fingers at joint position q (metres from open), at rest; only before stepping.
  virtual void set_finger_position(double q_m) = 0;
  /// Teleports a body (for settled object poses); zero velocity.
  virtual void set_body_pose(int body, const Pose& X_WB) = 0;
  virtual void step() = 0;
  virtual BodyState body_state(int body) const = 0;
  /// Joint position of the left (0) or right (1) finger, metres from open.
  virtual double finger_position(int side) const = 0;
  /// Contacts found in the last step, with forces.
  virtual const std::vector<Contact>& contacts() const = 0;
  /// Starts the world over for the next grasp (MuJoCo's mj_resetData): every body at X_WB[id]
  /// (index = body id; the fingers' entries at their open pose on the base's, as the model's
  /// description has them), at rest; the base still, the finger drive off, no contact history,
  /// the clock at zero. Afterwards the world steps bit for bit as a world that the same model's
  /// make_world() just made and reset to the same poses: a grasp's numbers must not depend on
  /// what its world simulated before, or results would depend on how grasps fall on threads.
  virtual void reset(const std::vector<Pose>& X_WB) = 0;
};

/// A compiled description: settings parsed and checked, engine objects that depend only on the
/// description prepared. Immutable; worlds made from it may step on different threads at once
/// (one thread per world). A world keeps its model alive.
class Model {
 public:
  virtual ~Model() = default;
  virtual const ModelDesc& desc() const = 0;
  /// A world at the description's initial poses.
  virtual std::unique_ptr<World> make_world() const = 0;
};

class Engine {
 public:
  virtual ~Engine() = default;
  /// Settings this engine understands, with their defaults, for validation and docs.
  virtual std::map<std::string, std::string> default_settings() const = 0;
  /// How this engine turns core's contact points into forces, for reports.
  virtual std::string contact_handling() const = 0;
  /// Compiles a description; throws std::invalid_argument for an unknown or malformed setting.
  virtual std::shared_ptr<const Model> compile(const ModelDesc& desc) const = 0;
  /// One world of a description of its own: compile(desc)->make_world().
  std::unique_ptr<World> build(const ModelDesc& desc) const { return compile(desc)->make_world(); }
  /// For an engine whose friction never sticks (no `stiction` capability): the transition
  /// velocity v_t of its regularized friction with these settings (the engine's defaults where
  /// a key is missing), at which a block below the slip angle creeps at v_t·tanθ/μ; core's
  /// analytic checks test that creep. 0 for Coulomb friction that sticks.
  virtual double friction_transition_velocity_m_s(const std::map<std::string, std::string>& settings) const {
    (void)settings;
    return 0;
  }
};

template <>
struct InterfaceVersion<FF_PLUGIN_ENGINE> {
  static constexpr std::uint32_t value = FF_SDK_ENGINE_VERSION;
};

}  // namespace ff
