// The Bullet engine (Bullet 3.24, double precision). Contacts come from core
// (sdk/contact.hpp): Bullet's own collision detection is switched off (every body is added
// with collision group and mask 0, so its broad phase pairs nothing), and before each step a
// pre-tick callback turns core's manifold of every touching pair into Bullet persistent
// manifolds (at most 4 points each, so a pair may take several), which the sequential-impulse
// solver then treats like its own. Each point carries its pair's μ itself, so Bullet's product
// of per-body friction values never enters; and ODE's contact softness, and a friction anchor
// where it stuck (friction_anchors.hpp). The gripper: a kinematic base, two fingers on
// btSliderConstraints with velocity motors capped at the grip force, coupled by the same
// centring feedback and rack spring as in the ODE engine.
#include <btBulletDynamicsCommon.h>
#include <BulletCollision/CollisionDispatch/btSimulationIslandManager.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "fingerforge/sdk/engine.hpp"
#include "fingerforge/sdk/engine_settings.hpp"
#include "fingerforge/sdk/finger_coupling.hpp"
#include "fingerforge/sdk/friction_anchors.hpp"
#include "fingerforge/sdk/number_text.hpp"
#include "fingerforge/sdk/plugin.hpp"

namespace {

using namespace ff;

// The settings (docs/engines.md): the fields here, their keys, defaults and ranges in
// settings_table() below.
struct Settings {
  // 500 iterations at ERP 0.1: with 100 at 0.2, 46 of the bracket's 130 alignment grasps (PFO,
  // every 10th) ended with fingers that never came to rest (the part wedged between fingers and
  // fixture, its support changing step to step: the iterations had not converged), and ODE and
  // Bullet agreed on 46 % of outcomes; 300 at 0.1: 6 and 78.5 %; 500 at 0.1: 3 and 83.8 %, at
  // 1.3× the time of 300 (ERP 0.05 or speculative contacts did not do better; split impulse for
  // every penetration and speculative points both made the incline's block slide too slowly)
  int solver_iterations;
  double erp;
  // share of last step's impulses the solver starts from: Bullet's default 0.85 left the peg
  // in a 90° V-groove chattering between its flanks (the fingers never came to rest), 0 (no
  // warm start) a pinched U-channel wall jittering off and on its finger; 0.5 holds both
  double warmstarting_factor;
  double coupling_gain;
  double coupling_stiffness;
  double coupling_damping;
  bool split_impulse;
  // Penetration shallower than this is not corrected (Bullet's linear slop). Off: the ERP push-out
  // of a wedged part's shallow resting contacts, every step along both flanks' normals, walked a
  // peg jammed in a 30° V-groove at μ = 0.8 (tan 30° < μ: it must stay put) 1.35 of its 3 mm to
  // the groove's bottom; a slop of 0.01–0.03 mm held it but made a block on an incline slide at
  // 0.25 instead of 0.55 m/s² (Coulomb). Tracked contacts and the friction anchors hold it now.
  double linear_slop_m;
  // ContactQuery::find_tracked's tolerance (0: contacts found afresh every step). Tracked, a
  // stuck point keeps its sample and so its anchor; found afresh every step the manifold picks
  // other samples, whose anchors (kept 20 steps out of contact) are stale, and a thin wall
  // pinched by fingers tilted 8° slipped 3.4 mm (1 mm allowed)
  double contact_tracking_m;
  // Share of a stuck contact's drift from its friction anchor (friction_anchors.hpp) that its
  // friction rows are asked to undo in one step (0: friction opposes velocity only)
  double anchor_erp;
  // Contact compliance per point (Bullet's BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING: the
  // point's ERP and CFM from a spring and a damper; 0: rigid points at the solver's ERP). The
  // default is ODE's contact softness (CFM 1e-6) at Bullet's ERP 0.1: dt·k/(dt·k + c) = 0.1 and
  // 1/(dt·k + c) = 1e-6 at 1 ms. Rigid, a perturbed heatshield part in its imprint fingers bore
  // on 1–3 points per finger and rolled out of them (14 of the 100 evaluation grasps dropped, 9
  // with it); ODE's own 2e8 / 8e5 (ERP 0.2) left the bracket's fingers unrested in 14 sweep grasps.
  double contact_stiffness_n_m;
  double contact_damping_n_s_m;
  // The twist a pair's points cannot resist, restored as torsional friction (a share; 0: none).
  // A uniformly pressed patch of area A resists a twist about its normal with up to μ·N times
  // its mean lever, (2/3)·√(A/π) for a disc; the pair's points resist μ·N times theirs, the mean
  // distance of the points from their centroid. The shortfall (none for a flat patch, whose
  // points sit near its rim; nearly all of it when the points are bunched) becomes each point's
  // spinning friction. Point contacts alone let a heatshield part pinched off its imprint at one
  // point per finger swing about the line through them during the lift.
  double torsional_friction;

};

const std::vector<SettingSpec<Settings>>& settings_table() {
  static const std::vector<SettingSpec<Settings>> table = [] {
    std::vector<SettingSpec<Settings>> t{
        {"solver_iterations", "500", 1, 10000, 1, &Settings::solver_iterations},
        {"erp", "0.1", 0, 1, 1, &Settings::erp},
        {"warmstarting_factor", "0.5", 0, 1, 1, &Settings::warmstarting_factor},
        {"split_impulse", "1", 0, 1, 1, &Settings::split_impulse},
        {"linear_slop_mm", "0", 0, 1, 1e-3, &Settings::linear_slop_m},
        {"anchor_erp", "0.1", 0, 1, 1, &Settings::anchor_erp},
        {"contact_stiffness_n_m", "1e8", 0, 1e12, 1, &Settings::contact_stiffness_n_m},
        {"contact_damping_n_s_m", "9e5", 0, 1e12, 1, &Settings::contact_damping_n_s_m},
        {"torsional_friction", "1", 0, 10, 1, &Settings::torsional_friction}};
    add_shared_settings(t);
    return t;
  }();
  return table;
}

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

class BulletWorld;
using BulletModel = SettingsModel<Settings, BulletWorld>;  // the settings parsed once, for every world

class BulletWorld final : public World {
 public:
  explicit BulletWorld(std::shared_ptr<const BulletModel> model)
      : model_(std::move(model)), desc_(model_->desc()), set_(model_->settings()), dispatcher_(&config_),
        world_(&dispatcher_, &broadphase_, &solver_, &config_) {
    world_.setGravity(bt(desc_.gravity_W));
    btContactSolverInfo& info = world_.getSolverInfo();
    info.m_numIterations = set_.solver_iterations;
    info.m_erp = set_.erp;
    info.m_erp2 = set_.erp;
    info.m_splitImpulse = set_.split_impulse;
    info.m_linearSlop = set_.linear_slop_m;
    // friction directions fixed per contact point (see inject_contacts), with warm starting
    info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_ENABLE_FRICTION_DIRECTION_CACHING | SOLVER_USE_WARMSTARTING;
    info.m_warmstartingFactor = set_.warmstarting_factor;
    info.m_timeStep = desc_.time_step_s;
    // One solver group for the whole world: Bullet's islands come from its own broad phase,
    // which pairs nothing here, so split islands would separate bodies that core found touching.
    world_.getSimulationIslandManager()->setSplitIslands(false);
    world_.setInternalTickCallback(&BulletWorld::pre_tick, this, true);
    bodies_.resize(desc_.bodies.size(), nullptr);
    X_BC_.resize(desc_.bodies.size(), Pose::Identity());
    X_WB_.resize(desc_.bodies.size(), Pose::Identity());
    reset(desc_.initial_poses());
  }
  ~BulletWorld() override { clear(); }

  // What a world carries from one grasp to the next is Bullet's world with its solver,
  // dispatcher, broad phase and their pools, and this object's buffers. The rigid bodies and
  // sliders are made again (a body carries more state than its pose and velocity: interpolation
  // transforms, accumulated forces, a slider its motor's impulses), in the order a new world
  // makes them, so Bullet's arrays of bodies, constraints and manifolds have a new world's order.
  void reset(const std::vector<Pose>& X_WB) override {
    desc_.check_poses(X_WB);
    clear();
    solver_.reset();
    X_W0_ = X_WB;
    // the ground (body −1 of core's contacts): a static body without a shape of its own
    ground_ = add_rigid(-1, &empty_, 0, btVector3(0, 0, 0), btTransform::getIdentity(), false);
    for (std::size_t i = 0; i < desc_.bodies.size(); ++i) add_body(static_cast<int>(i), desc_.bodies[i], X_WB[i]);
    if (desc_.base >= 0) add_gripper();
    v_base_ = w_base_ = Vec3::Zero();
    motor_speed_ = motor_force_ = 0;
    last_q_[0] = last_q_[1] = 0;
    contacts_.clear();
    slipping_.clear();
    anchors_.clear();
    query_.reset();
    if (desc_.contact_model) query_ = desc_.contact_model->make_query();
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
      set_body_pose(id, finger_pose_closed_by(X_W0_[id], axis_W_, side == 0, q));
    }
  }
  void set_body_pose(int id, const Pose& X_WB) override {
    anchors_.clear();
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
    update_anchors();
  }
  BodyState body_state(int id) const override {
    BodyState s;
    const btRigidBody* b = bodies_[id];
    if (!b) {
      s.X_WB = X_W0_[id];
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
  // From the bodies as they are now: btSliderConstraint updates its own position only while the
  // solver prepares a step (getInfo1), so it would report the position from before the last
  // step, and after set_finger_position the one from before that. Recomputing its transforms
  // here changes nothing the solver reads: getInfo1 recomputes them before every step.
  double finger_position(int side) const override {
    btSliderConstraint* s = slider_[side];
    s->calculateTransforms(s->getRigidBodyA().getCenterOfMassTransform(), s->getRigidBodyB().getCenterOfMassTransform());
    return s->getLinDepth();
  }
  const std::vector<Contact>& contacts() const override { return contacts_; }

 private:
  btRigidBody* add_rigid(int id, btCollisionShape* shape, double mass, const btVector3& inertia, const btTransform& T,
                         bool kinematic) {
    auto ms = std::make_unique<btDefaultMotionState>(T);
    btRigidBody::btRigidBodyConstructionInfo ci(mass, ms.get(), shape, inertia);
    auto body = std::make_unique<btRigidBody>(ci);
    body->setUserIndex(id);
    body->setActivationState(DISABLE_DEACTIVATION);
    if (kinematic) body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    // group 0, mask 0: Bullet's broad phase pairs this body with nothing; contacts are core's
    world_.addRigidBody(body.get(), 0, 0);
    btRigidBody* raw = body.get();
    motion_.push_back(std::move(ms));
    rigid_.push_back(std::move(body));
    return raw;
  }

  // Removes every body and constraint (a world without them).
  void clear() {
    release_manifolds();
    for (auto& c : constraints_) world_.removeConstraint(c.get());
    for (auto& b : rigid_) world_.removeRigidBody(b.get());
    constraints_.clear();
    rigid_.clear();
    motion_.clear();
    slider_[0] = slider_[1] = nullptr;
    ground_ = nullptr;
  }

  void add_body(int id, const BodyDesc& bd, const Pose& X_WB) {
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
    const bool kinematic = bd.role == BodyRole::GripperBase;
    bodies_[id] = add_rigid(id, &empty_, bd.dynamic ? bd.mass_kg : 0.0, bt(principal), bt(X_WB * X_BC), kinematic);
  }

  void add_gripper() {
    const Pose& X_WG = X_W0_[desc_.base];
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
      X_WS.translation() = (X_W0_[id] * X_BC_[id]).translation();
      const btTransform inBase = bt(ffpose(base->getWorldTransform()).inverse() * X_WS);
      const btTransform inFinger = bt((X_W0_[id] * X_BC_[id]).inverse() * X_WS);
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
    // The rack acts on each slider's position as the last step began (Bullet's own measure,
    // updated while the solver prepares a step): its gain, stiffness and damping were tuned with
    // that one-step delay, and without it some bracket grasps never came to rest.
    const double qL = slider_[0]->getLinearPos(), qR = slider_[1]->getLinearPos();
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

  static void pre_tick(btDynamicsWorld* w, btScalar) { static_cast<BulletWorld*>(w->getWorldUserInfo())->inject_contacts(); }

  void release_manifolds() {
    for (const Slot& slot : slots_) dispatcher_.releaseManifold(slot.m);
    slots_.clear();
    active_.clear();
  }

  btRigidBody* rigid(int id) const { return id < 0 ? ground_ : bodies_[id]; }

  // The Bullet manifold that holds points [4·chunk, 4·chunk + 4) of pair (a, b): kept from step
  // to step, so that the solver can warm-start from the impulses of the last step.
  btPersistentManifold* manifold(int a, int b, int chunk) {
    for (Slot& slot : slots_)
      if (slot.a == a && slot.b == b && slot.chunk == chunk) {
        slot.used = true;
        return slot.m;
      }
    slots_.push_back({a, b, chunk, dispatcher_.getNewManifold(rigid(a), rigid(b)), true});
    return slots_.back().m;
  }

  // Core's manifold for the poses at the start of this step, as Bullet manifolds of at most
  // MANIFOLD_CACHE_SIZE points (a pair with more gets several). A point's normal on B points
  // from B towards A; the point on A lies `depth` behind the one on B along it.
  // Warm start: each new point takes the impulses (normal and both friction directions) of
  // last step's point of its pair nearest to it on A, within kWarmStartMatch_m; the friction
  // directions are a fixed basis of the normal (btPlaneSpace1), so that carried friction
  // impulses keep their meaning. Bullet's own manifolds persist the same way; without it the
  // sequential-impulse solver starts every step from zero, and a part pinched between two
  // fingers jitters: a U-channel wall lost and regained contact with a finger step to step.
  static constexpr double kWarmStartMatch_m = 0.0001;
  static constexpr double kNoRollingFriction_m = 1e-12;
  static constexpr double kSlip_m_s = 1e-4;  // a point slower than this sticks
  void inject_contacts() {
    points_.clear();
    if (!query_) return;
    for (std::size_t i = 0; i < bodies_.size(); ++i) X_WB_[i] = body_state(static_cast<int>(i)).X_WB;
    query_->find_tracked(X_WB_, true, set_.contact_tracking_m, points_);
    for (Slot& slot : slots_) slot.used = false;
    active_.clear();
    for (std::size_t begin = 0; begin < points_.size();) {
      const int a = points_[begin].body_a, b = points_[begin].body_b;
      std::size_t end = begin;
      while (end < points_.size() && points_[end].body_a == a && points_[end].body_b == b) ++end;
      btRigidBody *A = rigid(a), *B = rigid(b);
      // last step's points of this pair, from all its manifolds: core's reduction may order the
      // points differently from one step to the next
      old_.clear();
      for (const Slot& slot : slots_)
        if (slot.a == a && slot.b == b) {
          for (int k = 0; k < slot.m->getNumContacts(); ++k) old_.push_back(slot.m->getContactPoint(k));
          slot.m->clearManifold();
        }
      const double twist_m = set_.torsional_friction * missing_twist_lever(begin, end);
      for (std::size_t first = begin; first < end; first += MANIFOLD_CACHE_SIZE) {
        btPersistentManifold* m = manifold(a, b, static_cast<int>((first - begin) / MANIFOLD_CACHE_SIZE));
        active_.push_back(m);
        for (std::size_t i = first; i < std::min(end, first + MANIFOLD_CACHE_SIZE); ++i)
          m->addManifoldPoint(manifold_point(i, *A, *B, twist_m), true);
      }
      begin = end;
    }
    // pairs no longer touching
    for (std::size_t i = 0; i < slots_.size();) {
      if (slots_[i].used) {
        ++i;
        continue;
      }
      dispatcher_.releaseManifold(slots_[i].m);
      slots_.erase(slots_.begin() + static_cast<std::ptrdiff_t>(i));
    }
  }

  // Points [begin, end) of one pair: the mean twist lever of their patch as a disc of their
  // area, (2/3)·√(A/π), less the mean distance of the points from their centroid in the patch's
  // plane; never negative.
  double missing_twist_lever(std::size_t begin, std::size_t end) const {
    double area = 0;
    Vec3 c = Vec3::Zero(), n = Vec3::Zero();
    for (std::size_t i = begin; i < end; ++i) {
      area += points_[i].area_m2;
      c += points_[i].p_W;
      n += points_[i].n_W;
    }
    const double count = static_cast<double>(end - begin);
    c /= count;
    n = n.norm() > 1e-9 ? Vec3(n.normalized()) : points_[begin].n_W;
    double spread = 0;
    for (std::size_t i = begin; i < end; ++i) {
      const Vec3 d = points_[i].p_W - c;
      spread += (d - n * n.dot(d)).norm();
    }
    return std::max(0.0, (2.0 / 3.0) * std::sqrt(area / std::numbers::pi) - spread / count);
  }

  btManifoldPoint manifold_point(std::size_t i, const btRigidBody& A, const btRigidBody& B, double twist_m) const {
    const ContactPoint& p = points_[i];
    const btVector3 n = bt(p.n_W);
    const btVector3 on_B = bt(Vec3(p.p_W + 0.5 * p.depth_m * p.n_W)), on_A = bt(Vec3(p.p_W - 0.5 * p.depth_m * p.n_W));
    btManifoldPoint pt(A.getWorldTransform().invXform(on_A), B.getWorldTransform().invXform(on_B), n, -p.depth_m);
    pt.m_positionWorldOnA = on_A;
    pt.m_positionWorldOnB = on_B;
    pt.m_combinedFriction = desc_.mu_between(p.body_a, p.body_b);
    pt.m_combinedRestitution = desc_.material.restitution;
    // Bullet bounds each friction direction alone (a pyramid): a point that slips gets its first
    // direction along its slip, so that its friction is μN against the slip, not up to √2 μN
    // across both (a ring contact spinning got 4/π of Coulomb's torsion); a point that sticks
    // keeps the plane's fixed directions.
    const btVector3 v = A.getVelocityInLocalPoint(on_A - A.getCenterOfMassPosition()) -
                        B.getVelocityInLocalPoint(on_B - B.getCenterOfMassPosition());
    const btVector3 v_t = v - n * n.dot(v);
    if (v_t.length() > kSlip_m_s) {
      pt.m_lateralFrictionDir1 = v_t.normalized();
      pt.m_lateralFrictionDir2 = n.cross(pt.m_lateralFrictionDir1);
    } else {
      btPlaneSpace1(n, pt.m_lateralFrictionDir1, pt.m_lateralFrictionDir2);
    }
    pt.m_contactPointFlags |= BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
    if (twist_m > 0) {
      // Bullet's spinning friction bounds a point's twist impulse by this length times its normal
      // impulse; it is applied only together with rolling friction, kept negligible here
      pt.m_combinedSpinningFriction = pt.m_combinedFriction * twist_m;
      pt.m_combinedRollingFriction = kNoRollingFriction_m;
    }
    if (set_.contact_stiffness_n_m > 0) {
      pt.m_contactPointFlags |= BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING;
      pt.m_combinedContactStiffness1 = set_.contact_stiffness_n_m;
      pt.m_combinedContactDamping1 = set_.contact_damping_n_s_m;
    }
    // A stuck point's friction rows aim to bring its two anchored material points back together
    // (Bullet's target relative velocity of A against B along each friction direction), so
    // that a drift the iterations leave — the push-out of a wedged part along slanted normals —
    // does not add up step after step.
    if (const FrictionAnchor* an = anchors_.find(points_, i)) {
      const Vec3 u = FrictionAnchors::stretch(p, *an, X_WB_);
      const double k = -set_.anchor_erp / desc_.time_step_s;
      pt.m_contactMotion1 = k * u.dot(ff3(pt.m_lateralFrictionDir1));
      pt.m_contactMotion2 = k * u.dot(ff3(pt.m_lateralFrictionDir2));
    }
    const btManifoldPoint* near = nullptr;
    btScalar best = kWarmStartMatch_m * kWarmStartMatch_m;
    for (const btManifoldPoint& o : old_) {
      const btScalar d2 = (o.m_localPointA - pt.m_localPointA).length2();
      if (d2 < best) {
        best = d2;
        near = &o;
      }
    }
    if (near && near->m_normalWorldOnB.dot(n) > 0.999) {  // the same contact, facing the same way
      pt.m_appliedImpulse = near->m_appliedImpulse;
      // the friction impulse warm-started in this point's directions
      const btVector3 f = near->m_lateralFrictionDir1 * near->m_appliedImpulseLateral1 + near->m_lateralFrictionDir2 * near->m_appliedImpulseLateral2;
      pt.m_appliedImpulseLateral1 = f.dot(pt.m_lateralFrictionDir1);
      pt.m_appliedImpulseLateral2 = f.dot(pt.m_lateralFrictionDir2);
    }
    return pt;
  }

  // The forces of the step just taken, from the impulses Bullet applied at core's points (in
  // the order core gave them).
  void read_contacts() {
    contacts_.clear();
    slipping_.clear();
    const double dt = desc_.time_step_s;
    for (const btPersistentManifold* pm : active_) {
      const int a = pm->getBody0()->getUserIndex(), b = pm->getBody1()->getUserIndex();
      for (int k = 0; k < pm->getNumContacts(); ++k) {
        const btManifoldPoint& p = pm->getContactPoint(k);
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
        // at the friction bound (both directions are boxed by μ times the normal impulse): slipping
        const double cap = p.m_combinedFriction * std::max(0.0, static_cast<double>(p.getAppliedImpulse()));
        slipping_.push_back(std::max(std::abs(p.m_appliedImpulseLateral1), std::abs(p.m_appliedImpulseLateral2)) >= kSlipShare * cap);
      }
    }
  }

  // Every point of the step just taken keeps its sample's anchor while it stuck, and gets a new
  // one where it is when it slipped (or is new); anchors of samples out of contact are kept a
  // few steps (FrictionAnchors::kIdleSteps), as a resting part loses and regains a contact.
  static constexpr double kSlipShare = 0.99;
  void update_anchors() {
    if (set_.anchor_erp <= 0 || contacts_.size() != points_.size()) return;
    anchors_.update(points_, X_WB_, [&](std::size_t i, FrictionAnchor& an, const FrictionAnchor& fresh) {
      if (slipping_[i]) an = fresh;
    });
  }

  std::shared_ptr<const BulletModel> model_;
  const ModelDesc& desc_;
  const Settings& set_;
  std::vector<Pose> X_W0_;  // the poses of the last reset (the static bodies' until the next)
  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_;
  btEmptyShape empty_;  // every body's shape: collision is core's
  btRigidBody* ground_ = nullptr;
  std::unique_ptr<ContactQuery> query_;
  struct Slot {
    int a, b, chunk;
    btPersistentManifold* m;
    bool used;
  };
  std::vector<Slot> slots_;                   // the manifolds kept across steps
  std::vector<btPersistentManifold*> active_;  // this step's, in core's order
  std::vector<btManifoldPoint> old_;          // scratch of inject_contacts
  std::vector<Pose> X_WB_;
  std::vector<ContactPoint> points_;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_;
  std::vector<std::unique_ptr<btRigidBody>> rigid_;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints_;
  std::vector<btRigidBody*> bodies_;
  std::vector<Pose> X_BC_;
  btSliderConstraint* slider_[2] = {nullptr, nullptr};
  Vec3 axis_W_ = Vec3::UnitX(), v_base_ = Vec3::Zero(), w_base_ = Vec3::Zero();
  double motor_speed_ = 0, motor_force_ = 0, last_q_[2] = {0, 0};
  std::vector<Contact> contacts_;
  std::vector<bool> slipping_;  // per contact of the last step: friction at its bound
  FrictionAnchors anchors_;     // where the last step's points stuck
};

class BulletEngine final : public Engine {
 public:
  std::map<std::string, std::string> default_settings() const override { return setting_defaults(settings_table()); }
  std::string contact_handling() const override { return "core field contacts as injected Bullet manifolds (sequential impulses)"; }
  std::shared_ptr<const Model> compile(const ModelDesc& d) const override {
    return std::make_shared<BulletModel>(d, settings_table(), "bullet");
  }
};

const char* const kCaps[] = {"core-contacts", "double-precision", "stiction", "kinematic-base", "coupled-fingers", "contact-forces", nullptr};

}  // namespace

FINGERFORGE_PLUGIN(FF_PLUGIN_ENGINE, "bullet", "0.1.0", "Bullet 3.24 (double): core contacts as injected manifolds, sequential impulses",
                   BulletEngine, kCaps)
