// The Bullet engine (Bullet 3.24, double precision). Every solid arrives as box parts from
// core: a moving body is a btCompoundShape of btBoxShapes (convex pieces with Bullet's
// box-box manifold of up to 4 points per pair, which is what holds a pinch), a static one the
// same compound on a static body. Margins are kept at 0.1 mm: Bullet's default 4 mm margin
// inflates shapes and lets pinched objects float. The gripper: a kinematic base, two fingers
// on btSliderConstraints with velocity motors capped at the grip force, coupled by the same
// centring feedback and rack spring as in the ODE engine. Friction per pair of roles through
// Bullet's combined-friction callback (Bullet multiplies the bodies' values otherwise).
#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "fingerforge/engine_api.hpp"
#include "fingerforge/finger_coupling.hpp"
#include "fingerforge/number_text.hpp"
#include "fingerforge/plugin_api.hpp"

namespace {

using namespace ff;

struct Settings {
  int solver_iterations = 100;
  double erp = 0.2;
  double margin_m = 0.0001;
  double coupling_gain = 50.0;
  double coupling_stiffness = 1e3;
  double coupling_damping = 20;
  bool split_impulse = true;

  static std::map<std::string, std::string> defaults() {
    return {{"solver_iterations", "100"}, {"erp", "0.2"}, {"margin_mm", "0.1"}, {"coupling_gain", "50"},
            {"coupling_stiffness_n_m", "1e3"}, {"coupling_damping_n_s_m", "20"}, {"split_impulse", "1"}};
  }
  explicit Settings(const std::map<std::string, std::string>& s) {
    for (const auto& [k, v] : s) {
      auto num = [&](double lo, double hi) { return setting_number(k, v, lo, hi); };
      if (k == "solver_iterations") solver_iterations = static_cast<int>(num(1, 10000));
      else if (k == "erp") erp = num(0, 1);
      else if (k == "margin_mm") margin_m = num(0, 10) * 1e-3;
      else if (k == "coupling_gain") coupling_gain = num(0, 1e4);
      else if (k == "coupling_stiffness_n_m") coupling_stiffness = num(0, 1e6);
      else if (k == "coupling_damping_n_s_m") coupling_damping = num(0, 1e3);
      else if (k == "split_impulse") split_impulse = num(0, 1) != 0;
      else throw unknown_setting("bullet", k, defaults());
    }
  }
};

btVector3 bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
Vec3 ff3(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }
btTransform bt(const Pose& X) {
  const Mat3& R = X.linear();
  btMatrix3x3 m(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(m, bt(Vec3(X.translation())));
}
Pose ffpose(const btTransform& T) {
  Pose X = Pose::Identity();
  const btMatrix3x3& m = T.getBasis();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) X.linear()(i, j) = m[i][j];
  X.translation() = ff3(T.getOrigin());
  return X;
}

// Each collision object carries its body id (user index) and a pointer to its world's
// material table (user pointer), so that the global callbacks can give every pair its μ.
struct MaterialTable {
  ContactMaterial material;
  std::vector<BodyRole> roles;
  BodyRole role(int id) const { return id < 0 ? BodyRole::Fixture : roles[id]; }
};
btScalar combined_friction(const btCollisionObject* a, const btCollisionObject* b) {
  const auto* t = static_cast<const MaterialTable*>(a->getUserPointer());
  if (!t) t = static_cast<const MaterialTable*>(b->getUserPointer());
  if (!t) return a->getFriction() * b->getFriction();
  return t->material.mu(t->role(a->getUserIndex()), t->role(b->getUserIndex()));
}
btScalar combined_restitution(const btCollisionObject* a, const btCollisionObject* b) {
  const auto* t = static_cast<const MaterialTable*>(a->getUserPointer());
  if (!t) t = static_cast<const MaterialTable*>(b->getUserPointer());
  return t ? t->material.restitution : 0;
}

class BulletWorld final : public World {
 public:
  explicit BulletWorld(const WorldDesc& d)
      : desc_(d), set_(d.settings), dispatcher_(&config_), world_(&dispatcher_, &broadphase_, &solver_, &config_) {
    static std::once_flag once;
    std::call_once(once, [] {
      gCalculateCombinedFrictionCallback = &combined_friction;
      gCalculateCombinedRestitutionCallback = &combined_restitution;
    });
    table_.material = d.material;
    for (const auto& b : d.bodies) table_.roles.push_back(b.role);
    world_.setGravity(bt(d.gravity_W));
    btContactSolverInfo& info = world_.getSolverInfo();
    info.m_numIterations = set_.solver_iterations;
    info.m_erp = set_.erp;
    info.m_erp2 = set_.erp;
    info.m_splitImpulse = set_.split_impulse;
    info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
    info.m_timeStep = d.time_step_s;
    if (d.ground_plane) {
      auto shape = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), d.ground_z_m);
      add_rigid(-1, shape.get(), 0, btVector3(0, 0, 0), btTransform::getIdentity(), false);
      shapes_.push_back(std::move(shape));
    }
    bodies_.resize(d.bodies.size(), nullptr);
    X_BC_.resize(d.bodies.size(), Pose::Identity());
    for (std::size_t i = 0; i < d.bodies.size(); ++i) add_body(static_cast<int>(i), d.bodies[i]);
    if (d.base >= 0) add_gripper();
  }
  ~BulletWorld() override {
    for (auto& c : constraints_) world_.removeConstraint(c.get());
    for (auto& b : rigid_) world_.removeRigidBody(b.get());
  }

  void set_base_velocity(const Vec3& v, const Vec3& w) override {
    v_base_ = v;
    w_base_ = w;
  }
  void set_finger_motor(double speed, double force) override {
    motor_speed_ = speed;
    motor_force_ = force;
  }
  void set_finger_position(double q) override {
    for (int side = 0; side < 2; ++side) {
      const int id = side == 0 ? desc_.finger_left : desc_.finger_right;
      const Vec3 axis = side == 0 ? axis_W_ : Vec3(-axis_W_);
      Pose X = desc_.bodies[id].X_WB;
      X.translation() += axis * q;
      set_body_pose(id, X);
    }
  }
  void set_body_pose(int id, const Pose& X_WB) override {
    btRigidBody* b = bodies_[id];
    if (!b) return;
    const btTransform T = bt(X_WB * X_BC_[id]);
    b->setWorldTransform(T);
    b->setInterpolationWorldTransform(T);
    if (b->getMotionState()) b->getMotionState()->setWorldTransform(T);
    b->setLinearVelocity(btVector3(0, 0, 0));
    b->setAngularVelocity(btVector3(0, 0, 0));
    b->clearForces();
  }

  void step() override {
    const double dt = desc_.time_step_s;
    if (desc_.base >= 0) {
      // The kinematic base: Bullet derives its velocity from the motion-state transform.
      btRigidBody* base = bodies_[desc_.base];
      Pose X = ffpose(base->getWorldTransform());
      X.translation() += v_base_ * dt;
      if (w_base_.norm() > 0) X.linear() = Eigen::AngleAxisd(w_base_.norm() * dt, w_base_.normalized()) * X.linear();
      base->getMotionState()->setWorldTransform(bt(X));
      drive_fingers();
    }
    world_.stepSimulation(dt, 0, dt);
    read_contacts();
  }
  BodyState body_state(int id) const override {
    BodyState s;
    const btRigidBody* b = bodies_[id];
    if (!b) {
      s.X_WB = desc_.bodies[id].X_WB;
      return s;
    }
    const bool kinematic = b->isKinematicObject();
    btTransform T;
    if (kinematic) b->getMotionState()->getWorldTransform(T);
    else T = b->getWorldTransform();
    const Pose X_WC = ffpose(T);
    s.X_WB = X_WC * X_BC_[id].inverse();
    s.w_WB = kinematic ? w_base_ : ff3(b->getAngularVelocity());
    const Vec3 v_com = kinematic ? v_base_ : ff3(b->getLinearVelocity());
    s.v_WB = v_com + s.w_WB.cross(s.X_WB.translation() - X_WC.translation());
    return s;
  }
  double finger_position(int side) const override { return slider_[side]->getLinearPos(); }
  const std::vector<Contact>& contacts() const override { return contacts_; }

 private:
  btRigidBody* add_rigid(int id, btCollisionShape* shape, double mass, const btVector3& inertia, const btTransform& T,
                         bool kinematic) {
    auto ms = std::make_unique<btDefaultMotionState>(T);
    btRigidBody::btRigidBodyConstructionInfo ci(mass, ms.get(), shape, inertia);
    auto body = std::make_unique<btRigidBody>(ci);
    body->setUserIndex(id);
    body->setUserPointer(&table_);
    body->setActivationState(DISABLE_DEACTIVATION);
    if (kinematic) body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    world_.addRigidBody(body.get());
    btRigidBody* raw = body.get();
    motion_.push_back(std::move(ms));
    rigid_.push_back(std::move(body));
    return raw;
  }

  void add_body(int id, const BodyDesc& bd) {
    // Bullet's body frame is the principal frame at the centre of mass: X_BC maps it into ours.
    Pose X_BC = Pose::Identity();
    Vec3 principal = Vec3::Zero();
    if (bd.dynamic) {
      Eigen::SelfAdjointEigenSolver<Mat3> eig(bd.I_Bcm);
      Mat3 R = eig.eigenvectors();
      if (R.determinant() < 0) R.col(2) = -R.col(2);
      X_BC.linear() = R;
      X_BC.translation() = bd.p_BBcm;
      principal = eig.eigenvalues();
    }
    X_BC_[id] = X_BC;
    auto compound = std::make_unique<btCompoundShape>(true, bd.geometry ? static_cast<int>(bd.geometry->boxes.size()) : 0);
    if (bd.geometry)
      for (const BoxPart& part : bd.geometry->boxes) {
        auto box = std::make_unique<btBoxShape>(bt(part.half_extents_m));
        box->setMargin(std::min(set_.margin_m, part.half_extents_m.minCoeff() * 0.5));
        compound->addChildShape(bt(X_BC.inverse() * part.X_BP), box.get());
        shapes_.push_back(std::move(box));
      }
    const bool kinematic = bd.role == BodyRole::GripperBase;
    if (compound->getNumChildShapes() == 0 && !bd.dynamic && !kinematic) {
      shapes_.push_back(std::move(compound));
      return;  // nothing to collide (a fixture-less scene's empty fixture)
    }
    bodies_[id] = add_rigid(id, compound.get(), bd.dynamic ? bd.mass_kg : 0.0, bt(principal), bt(bd.X_WB * X_BC), kinematic);
    shapes_.push_back(std::move(compound));
  }

  void add_gripper() {
    const Pose& X_WG = desc_.bodies[desc_.base].X_WB;
    axis_W_ = X_WG.linear() * desc_.closing_axis_B.normalized();
    btRigidBody* base = bodies_[desc_.base];
    for (int side = 0; side < 2; ++side) {
      const int id = side == 0 ? desc_.finger_left : desc_.finger_right;
      btRigidBody* finger = bodies_[id];
      // A frame whose x axis is this finger's closing direction, at the finger's open pose.
      const Vec3 x = side == 0 ? axis_W_ : Vec3(-axis_W_);
      Mat3 R;
      R.col(0) = x;
      R.col(1) = x.unitOrthogonal();
      R.col(2) = x.cross(R.col(1));
      Pose X_WS = Pose::Identity();
      X_WS.linear() = R;
      X_WS.translation() = (desc_.bodies[id].X_WB * X_BC_[id]).translation();
      const btTransform inBase = bt(ffpose(base->getWorldTransform()).inverse() * X_WS);
      const btTransform inFinger = bt((desc_.bodies[id].X_WB * X_BC_[id]).inverse() * X_WS);
      auto s = std::make_unique<btSliderConstraint>(*base, *finger, inBase, inFinger, true);
      s->setLowerLinLimit(0.0);
      s->setUpperLinLimit(desc_.travel_m);
      s->setLowerAngLimit(0.0);
      s->setUpperAngLimit(0.0);
      s->setPoweredLinMotor(true);
      world_.addConstraint(s.get(), true);
      slider_[side] = s.get();
      constraints_.push_back(std::move(s));
    }
  }

  void drive_fingers() {
    const double qL = finger_position(0), qR = finger_position(1);
    const double dt = desc_.time_step_s;
    const RackDrive r = rack_drive(motor_speed_, set_.coupling_gain, set_.coupling_stiffness, set_.coupling_damping, qL, qR,
                                   (qL - last_q_[0]) / dt, (qR - last_q_[1]) / dt);
    last_q_[0] = qL;
    last_q_[1] = qR;
    slider_[0]->setTargetLinMotorVelocity(r.v_left);
    slider_[1]->setTargetLinMotorVelocity(r.v_right);
    slider_[0]->setMaxLinMotorForce(motor_force_);
    slider_[1]->setMaxLinMotorForce(motor_force_);
    bodies_[desc_.finger_left]->applyCentralForce(bt(Vec3(axis_W_ * r.force_N)));
    bodies_[desc_.finger_right]->applyCentralForce(bt(Vec3(axis_W_ * r.force_N)));
  }

  void read_contacts() {
    contacts_.clear();
    const double dt = desc_.time_step_s;
    const int n = dispatcher_.getNumManifolds();
    for (int m = 0; m < n; ++m) {
      const btPersistentManifold* pm = dispatcher_.getManifoldByIndexInternal(m);
      const int a = pm->getBody0()->getUserIndex(), b = pm->getBody1()->getUserIndex();
      for (int k = 0; k < pm->getNumContacts(); ++k) {
        const btManifoldPoint& p = pm->getContactPoint(k);
        if (p.getDistance() > 1e-5) continue;  // kept by Bullet for the next steps, not touching
        Contact c;
        c.body_a = a;
        c.body_b = b;
        c.p_W = 0.5 * (ff3(p.getPositionWorldOnA()) + ff3(p.getPositionWorldOnB()));
        c.n_W = ff3(p.m_normalWorldOnB);  // on B, pointing towards A: into a from b
        c.depth_m = std::max(0.0, -static_cast<double>(p.getDistance()));
        c.f_a_W = (c.n_W * p.getAppliedImpulse() + ff3(p.m_lateralFrictionDir1) * p.m_appliedImpulseLateral1 +
                   ff3(p.m_lateralFrictionDir2) * p.m_appliedImpulseLateral2) /
                  dt;
        contacts_.push_back(c);
      }
    }
    // the order of Bullet's manifolds follows its broadphase; sort so that reports are stable
    std::sort(contacts_.begin(), contacts_.end(), [](const Contact& x, const Contact& y) {
      if (x.body_a != y.body_a) return x.body_a < y.body_a;
      if (x.body_b != y.body_b) return x.body_b < y.body_b;
      return std::lexicographical_compare(x.p_W.data(), x.p_W.data() + 3, y.p_W.data(), y.p_W.data() + 3);
    });
  }

  WorldDesc desc_;
  Settings set_;
  MaterialTable table_;
  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_;
  std::vector<std::unique_ptr<btRigidBody>> rigid_;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints_;
  std::vector<btRigidBody*> bodies_;
  std::vector<Pose> X_BC_;
  btSliderConstraint* slider_[2] = {nullptr, nullptr};
  Vec3 axis_W_ = Vec3::UnitX(), v_base_ = Vec3::Zero(), w_base_ = Vec3::Zero();
  double motor_speed_ = 0, motor_force_ = 0, last_q_[2] = {0, 0};
  std::vector<Contact> contacts_;
};

class BulletEngine final : public Engine {
 public:
  std::map<std::string, std::string> default_settings() const override { return Settings::defaults(); }
  std::string narrow_phase() const override { return "bullet box-box (compound of core's box parts)"; }
  std::unique_ptr<World> build(const WorldDesc& d) const override { return std::make_unique<BulletWorld>(d); }
};

const char* const kCaps[] = {"box-parts", "multi-point-manifold", "double-precision", "stiction", "kinematic-base", "coupled-fingers", "contact-forces", nullptr};

}  // namespace

FINGERFORGE_PLUGIN(FF_PLUGIN_ENGINE, "bullet", "0.1.0", "Bullet 3.24 (double): compound box parts, sequential impulses",
                   BulletEngine, kCaps)
