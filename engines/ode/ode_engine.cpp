// The ODE engine. Contact strategy (measured, see docs/engines.md): every solid arrives as a
// set of boxes from core, collided with ODE's dBox–dBox routine, which returns a multi-point
// manifold (up to max_contacts points per pair); contacts are dContactApprox1 friction
// pyramids with μ as a coefficient. The broad phase is this file's own, per pair of bodies
// (see collide()): ODE's spaces spent a quarter of a grasp's time finding the few box pairs.
// The world is stepped with dWorldStep (the direct solver): with QuickStep the pinched object
// and both fingers drift sideways together, and QuickStep reorders constraints with ODE's
// global random generator, which would make results depend on the thread schedule.
#include <ode/ode.h>

#include <cstdarg>
#include <cstdio>

#include <algorithm>
#include <array>
#include <map>
#include <mutex>
#include <stdexcept>

#include "fingerforge/contact_reduction.hpp"
#include "fingerforge/engine_api.hpp"
#include "fingerforge/finger_coupling.hpp"
#include "fingerforge/number_text.hpp"
#include "fingerforge/plugin_api.hpp"

namespace {

using namespace ff;

struct Settings {
  double erp = 0.2;
  double cfm = 1e-10;
  double contact_erp = 0.2;
  double contact_cfm = 1e-6;
  int max_contacts = 8;            // per pair of box parts (dCollide)
  int max_contacts_per_pair = 6;   // per pair of bodies, after reduction (docs/performance.md)
  double coupling_gain = 50.0;  // 1/s: finger-centring feedback on the motor targets
  double coupling_stiffness = 1e3;  // N/m: the rack, as a spring between the two joint positions
  double coupling_damping = 20;     // N·s/m
  double surface_layer_m = 0.00005;

  static std::map<std::string, std::string> defaults() {
    return {{"erp", "0.2"},         {"cfm", "1e-10"},           {"contact_erp", "0.2"},
            {"contact_cfm", "1e-6"}, {"max_contacts", "8"},    {"coupling_gain", "50"},
            {"max_contacts_per_pair", "6"}, {"coupling_stiffness_n_m", "1e3"}, {"coupling_damping_n_s_m", "20"},
            {"surface_layer_mm", "0.05"}};
  }
  explicit Settings(const std::map<std::string, std::string>& s) {
    for (const auto& [k, v] : s) {
      auto num = [&](double lo, double hi) { return setting_number(k, v, lo, hi); };
      if (k == "erp") erp = num(0, 1);
      else if (k == "cfm") cfm = num(0, 1);
      else if (k == "contact_erp") contact_erp = num(0, 1);
      else if (k == "contact_cfm") contact_cfm = num(0, 1);
      else if (k == "max_contacts") max_contacts = static_cast<int>(num(1, 64));
      else if (k == "max_contacts_per_pair") max_contacts_per_pair = static_cast<int>(num(1, 1000));
      else if (k == "coupling_gain") coupling_gain = num(0, 1e4);
      else if (k == "coupling_stiffness_n_m") coupling_stiffness = num(0, 1e6);
      else if (k == "coupling_damping_n_s_m") coupling_damping = num(0, 1e3);
      else if (k == "surface_layer_mm") surface_layer_m = num(0, 10) * 1e-3;
      else throw unknown_setting("ode", k, defaults());
    }
  }
};

// ODE's default handlers abort the process on an error and print solver messages ("LCP
// internal error") to stderr. An error becomes an exception, which core records as a
// `failure: simulation`; messages are counted, not printed.
thread_local long g_ode_messages = 0;
[[noreturn]] void ode_error(int num, const char* msg, va_list ap) {
  char buf[512];
  std::vsnprintf(buf, sizeof buf, msg, ap);
  throw std::runtime_error("ODE error " + std::to_string(num) + ": " + buf);
}
void ode_message(int, const char*, va_list) { ++g_ode_messages; }

void ensure_ode_thread() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetErrorHandler(&ode_error);
    dSetDebugHandler(&ode_error);
    dSetMessageHandler(&ode_message);
  });
  thread_local bool allocated = false;
  if (!allocated) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    allocated = true;
  }
}

void to_ode(const Mat3& R, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[i * 4 + j] = R(i, j);
    out[i * 4 + 3] = 0;
  }
}

Mat3 from_ode(const dReal* R) {
  Mat3 M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M(i, j) = R[i * 4 + j];
  return M;
}

class OdeWorld final : public World {
 public:
  OdeWorld(const WorldDesc& d) : desc_(d), set_(d.settings) {
    ensure_ode_thread();
    world_ = dWorldCreate();
    // Each world gets its own (single-threaded) stepping implementation: ODE's default one is
    // shared by all worlds of the process and crashes when worlds step on several threads.
    threading_ = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_), threading_);
    contact_group_ = dJointGroupCreate(0);
    dWorldSetGravity(world_, d.gravity_W.x(), d.gravity_W.y(), d.gravity_W.z());
    dWorldSetERP(world_, set_.erp);
    dWorldSetCFM(world_, set_.cfm);
    dWorldSetContactSurfaceLayer(world_, set_.surface_layer_m);
    dWorldSetAutoDisableFlag(world_, 0);
    if (d.ground_plane) plane_ = dCreatePlane(nullptr, 0, 0, 1, d.ground_z_m);
    bodies_.resize(d.bodies.size(), nullptr);
    geoms_.resize(d.bodies.size());
    aabbs_.resize(d.bodies.size());
    com_.resize(d.bodies.size(), Vec3::Zero());
    for (std::size_t i = 0; i < d.bodies.size(); ++i) add_body(static_cast<int>(i), d.bodies[i]);
    if (d.base >= 0) add_gripper();
  }
  ~OdeWorld() override {
    dJointGroupDestroy(contact_group_);
    for (const auto& list : geoms_)
      for (dGeomID g : list) dGeomDestroy(g);
    if (plane_) dGeomDestroy(plane_);
    dWorldSetStepThreadingImplementation(world_, nullptr, nullptr);
    dWorldDestroy(world_);
    dThreadingFreeImplementation(threading_);
  }

  void set_base_velocity(const Vec3& v, const Vec3& w) override {
    dBodyID b = bodies_[desc_.base];
    // the base's frame origin and its COM coincide (com_ is zero for kinematic bodies)
    dBodySetLinearVel(b, v.x(), v.y(), v.z());
    dBodySetAngularVel(b, w.x(), w.y(), w.z());
  }
  void set_finger_motor(double speed, double force) override {
    motor_speed_ = speed;
    motor_force_ = force;
  }
  void set_finger_position(double q) override {
    // Only valid before stepping: re-place the fingers q along their closing axes.
    for (int side = 0; side < 2; ++side) {
      const int id = side == 0 ? desc_.finger_left : desc_.finger_right;
      const Vec3 axis = side == 0 ? axis_W_ : Vec3(-axis_W_);
      Pose X = desc_.bodies[id].X_WB;
      X.translation() += axis * q;
      set_body_pose(id, X);
    }
  }
  void set_body_pose(int id, const Pose& X_WB) override {
    dBodyID b = bodies_[id];
    if (!b) return;
    const Vec3 p = X_WB * com_[id];
    dBodySetPosition(b, p.x(), p.y(), p.z());
    dMatrix3 R;
    to_ode(X_WB.linear(), R);
    dBodySetRotation(b, R);
    dBodySetLinearVel(b, 0, 0, 0);
    dBodySetAngularVel(b, 0, 0, 0);
  }

  void step() override {
    if (desc_.base >= 0) drive_fingers();
    collide();
    dWorldStep(world_, desc_.time_step_s);
    read_forces();
    dJointGroupEmpty(contact_group_);
  }
  BodyState body_state(int id) const override {
    BodyState s;
    dBodyID b = bodies_[id];
    if (!b) {
      s.X_WB = desc_.bodies[id].X_WB;
      return s;
    }
    const dReal* p = dBodyGetPosition(b);
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* w = dBodyGetAngularVel(b);
    const Mat3 R = from_ode(dBodyGetRotation(b));
    s.X_WB.linear() = R;
    s.X_WB.translation() = Vec3(p[0], p[1], p[2]) - R * com_[id];
    s.w_WB = Vec3(w[0], w[1], w[2]);
    s.v_WB = Vec3(v[0], v[1], v[2]) + s.w_WB.cross(s.X_WB.translation() - Vec3(p[0], p[1], p[2]));
    return s;
  }
  double finger_position(int side) const override {
    return dJointGetSliderPosition(side == 0 ? slider_[0] : slider_[1]) + q0_[side];
  }
  const std::vector<Contact>& contacts() const override { return contacts_; }

 private:
  void add_body(int id, const BodyDesc& bd) {
    dBodyID body = nullptr;
    if (bd.dynamic) {
      body = dBodyCreate(world_);
      dMass m;
      dMassSetZero(&m);
      const Mat3& I = bd.I_Bcm;
      dMassSetParameters(&m, bd.mass_kg, 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
      dBodySetMass(body, &m);
      com_[id] = bd.p_BBcm;
    } else if (bd.role == BodyRole::GripperBase) {
      body = dBodyCreate(world_);
      dBodySetKinematic(body);
    }
    bodies_[id] = body;
    if (body) set_body_pose(id, bd.X_WB);
    if (!bd.geometry) return;
    for (const BoxPart& part : bd.geometry->boxes) {
      const Vec3 size = 2 * part.half_extents_m;
      dGeomID g = dCreateBox(nullptr, size.x(), size.y(), size.z());
      geoms_[id].push_back(g);
      dMatrix3 R;
      if (body) {
        dGeomSetBody(g, body);
        const Vec3 p = part.X_BP.translation() - com_[id];
        dGeomSetOffsetPosition(g, p.x(), p.y(), p.z());
        to_ode(part.X_BP.linear(), R);
        dGeomSetOffsetRotation(g, R);
      } else {
        const Pose X = bd.X_WB * part.X_BP;
        dGeomSetPosition(g, X.translation().x(), X.translation().y(), X.translation().z());
        to_ode(X.linear(), R);
        dGeomSetRotation(g, R);
      }
    }
    aabbs_[id].resize(geoms_[id].size());
  }

  void add_gripper() {
    const Pose& X_WG = desc_.bodies[desc_.base].X_WB;
    axis_W_ = X_WG.linear() * desc_.closing_axis_B.normalized();
    for (int side = 0; side < 2; ++side) {
      const int id = side == 0 ? desc_.finger_left : desc_.finger_right;
      dJointID j = dJointCreateSlider(world_, nullptr);
      dJointAttach(j, bodies_[id], bodies_[desc_.base]);
      const Vec3 axis = side == 0 ? axis_W_ : Vec3(-axis_W_);
      dJointSetSliderAxis(j, axis.x(), axis.y(), axis.z());
      dJointSetSliderParam(j, dParamLoStop, 0.0);
      dJointSetSliderParam(j, dParamHiStop, desc_.travel_m);
      slider_[side] = j;
    }
  }

  void drive_fingers() {
    // The rack (fingerforge/finger_coupling.hpp); its force pushes the leading finger back and
    // the lagging one on, with the base taking the reaction.
    const RackDrive r = rack_drive(motor_speed_, set_.coupling_gain, set_.coupling_stiffness, set_.coupling_damping,
                                   finger_position(0), finger_position(1), dJointGetSliderPositionRate(slider_[0]),
                                   dJointGetSliderPositionRate(slider_[1]));
    dJointSetSliderParam(slider_[0], dParamVel, r.v_left);
    dJointSetSliderParam(slider_[0], dParamFMax, motor_force_);
    dJointSetSliderParam(slider_[1], dParamVel, r.v_right);
    dJointSetSliderParam(slider_[1], dParamFMax, motor_force_);
    const Vec3 f = axis_W_ * r.force_N;
    dBodyAddForce(bodies_[desc_.finger_left], f.x(), f.y(), f.z());
    dBodyAddForce(bodies_[desc_.finger_right], f.x(), f.y(), f.z());
  }

  BodyRole role(int id) const { return id < 0 ? BodyRole::Fixture : desc_.bodies[id].role; }

  // World AABB of one part, as ODE lays it out: min x, max x, min y, max y, min z, max z.
  using Box6 = std::array<dReal, 6>;
  static bool overlap(const Box6& a, const Box6& b) {
    // touching counts (as in ODE's spaces): resting faces meet exactly
    return !(a[0] > b[1] || b[0] > a[1] || a[2] > b[3] || b[2] > a[3] || a[4] > b[5] || b[4] > a[5]);
  }

  // The broad phase. A world has at most five bodies, but hundreds of box parts, and nearly
  // every part of a body touches its neighbours, so a space over all parts tests mostly pairs
  // that can never collide. Here: per pair of bodies that may touch (not both static, not a
  // finger and the base it slides on), if their bounding boxes overlap, the parts of each
  // that reach into the other's box are tested against each other. Pairs are visited in body
  // id order and parts in their order, so the joints, and so the solution, have one fixed
  // order that depends on nothing else.
  void collide() {
    contacts_.clear();
    feedback_.clear();
    const int nb = static_cast<int>(bodies_.size());
    body_box_.assign(nb, Box6{1e300, -1e300, 1e300, -1e300, 1e300, -1e300});
    for (int i = 0; i < nb; ++i)
      for (std::size_t k = 0; k < geoms_[i].size(); ++k) {
        Box6& b = aabbs_[i][k];
        dGeomGetAABB(geoms_[i][k], b.data());
        for (int a = 0; a < 3; ++a) {
          body_box_[i][2 * a] = std::min(body_box_[i][2 * a], b[2 * a]);
          body_box_[i][2 * a + 1] = std::max(body_box_[i][2 * a + 1], b[2 * a + 1]);
        }
      }
    // Joint feedback must keep its address through the step: size it for the worst case first
    // (after clear(), resize zeroes every entry, which is what contacts without a joint report).
    const std::size_t pairs = static_cast<std::size_t>(nb) * (nb + 1) / 2;  // body pairs and plane pairs
    feedback_.resize(pairs * static_cast<std::size_t>(set_.max_contacts_per_pair));
    if (plane_)
      for (int j = 0; j < nb; ++j) {
        if (!bodies_[j]) continue;
        pending_.clear();
        for (std::size_t k = 0; k < geoms_[j].size(); ++k)
          if (aabbs_[j][k][4] <= desc_.ground_z_m) add_contacts(plane_, geoms_[j][k], -1, j);
        flush_pair();
      }
    for (int i = 0; i < nb; ++i)
      for (int j = i + 1; j < nb; ++j) {
        dBodyID bi = bodies_[i], bj = bodies_[j];
        if (!bi && !bj) continue;                         // static against static
        if (bi && bj && dAreConnected(bi, bj)) continue;  // a finger and the base it slides on
        if (geoms_[i].empty() || geoms_[j].empty() || !overlap(body_box_[i], body_box_[j])) continue;
        near_i_.clear();
        near_j_.clear();
        for (std::size_t k = 0; k < geoms_[i].size(); ++k)
          if (overlap(aabbs_[i][k], body_box_[j])) near_i_.push_back(k);
        for (std::size_t k = 0; k < geoms_[j].size(); ++k)
          if (overlap(aabbs_[j][k], body_box_[i])) near_j_.push_back(k);
        pending_.clear();
        for (std::size_t a : near_i_)
          for (std::size_t b : near_j_)
            if (overlap(aabbs_[i][a], aabbs_[j][b])) add_contacts(geoms_[i][a], geoms_[j][b], i, j);
        flush_pair();
      }
    feedback_.resize(contacts_.size());
  }

  // Reduces the pending contacts of one body pair and turns them into contacts and joints.
  void flush_pair() {
    if (pending_.empty()) return;
    reduce(pending_, static_cast<std::size_t>(set_.max_contacts_per_pair));
    for (const Pending& c : pending_) add_joint(c);
  }

  struct Pending {
    dContactGeom geom;
    int id1, id2;
  };

  // Keeps at most k contacts of one body pair, spread over the patch (contact_reduction.hpp);
  // distance in position and in normal direction scaled to 10 mm, so that the two faces of an
  // edge contact both stay.
  void reduce(std::vector<Pending>& list, std::size_t k) {
    if (list.size() <= k) return;
    feature_.resize(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
      const dContactGeom& g = list[i].geom;
      feature_[i] << g.pos[0], g.pos[1], g.pos[2], 0.01 * g.normal[0], 0.01 * g.normal[1], 0.01 * g.normal[2];
    }
    pick_spread_points(
        list.size(), k, [&](std::size_t i) { return list[i].geom.depth; },
        [&](std::size_t i, std::size_t j) { return (feature_[i] - feature_[j]).squaredNorm(); }, dist_, picked_);
    kept_.clear();
    for (std::size_t i : picked_) kept_.push_back(list[i]);
    list.swap(kept_);
  }

  // Narrow phase of one pair of parts, g1 of body id1 < id2 of g2 (id −1: the ground plane).
  void add_contacts(dGeomID g1, dGeomID g2, int id1, int id2) {
    dContactGeom cg[64];
    const int n = dCollide(g1, g2, set_.max_contacts, cg, sizeof(dContactGeom));
    for (int i = 0; i < n; ++i) pending_.push_back(Pending{cg[i], id1, id2});
  }

  void add_joint(const Pending& pc) {
    const dContactGeom& g = pc.geom;
    const int id1 = pc.id1, id2 = pc.id2;
    dBodyID b1 = id1 < 0 ? nullptr : bodies_[id1], b2 = bodies_[id2];
    const bool dyn1 = b1 && !dBodyIsKinematic(b1), dyn2 = b2 && !dBodyIsKinematic(b2);
    const double mu = desc_.material.mu(role(id1), role(id2));
    {
      Contact c;
      c.body_a = id1;
      c.body_b = id2;
      c.p_W = Vec3(g.pos[0], g.pos[1], g.pos[2]);
      c.n_W = Vec3(g.normal[0], g.normal[1], g.normal[2]);  // ODE: points into g1 from g2
      c.depth_m = g.depth;
      contacts_.push_back(c);
      if (!dyn1 && !dyn2) return;
      dContact ct{};
      ct.geom = g;
      const Vec3 n = corrected_normal(id1, id2, c.p_W, c.n_W);
      for (int a = 0; a < 3; ++a) ct.geom.normal[a] = n[a];
      contacts_.back().n_W = n;
      ct.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
      if (desc_.material.restitution > 0) {
        ct.surface.mode |= dContactBounce;
        ct.surface.bounce = desc_.material.restitution;
        ct.surface.bounce_vel = 0.01;
      }
      ct.surface.mu = mu;
      ct.surface.soft_erp = set_.contact_erp;
      ct.surface.soft_cfm = set_.contact_cfm;
      dJointID j = dJointCreateContact(world_, contact_group_, &ct);
      dJointAttach(j, b1, b2);
      dJointSetFeedback(j, &feedback_[contacts_.size() - 1]);
    }
  }

  // The contact normal from the true surfaces instead of the box faces (see SurfaceNormals).
  // Candidates, both as "into a from b": b's outward normal and a's inward one. Nearly
  // opposite surfaces (a tangent contact) average them; otherwise the candidate nearer the box
  // normal is the face of a face-against-edge contact and wins.
  Vec3 corrected_normal(int a, int b, const Vec3& p_W, const Vec3& raw) const {
    Vec3 cand[2];
    int n = 0;
    auto lookup = [&](int id, double sign) {
      if (id < 0) return;
      const auto& geom = desc_.bodies[id].geometry;
      if (!geom || !geom->normals) return;
      const Pose X = body_state(id).X_WB;
      Vec3 n_B;
      if (geom->normals->normal_at(X.inverse() * p_W, 1.5 * geom->cell_m, n_B)) cand[n++] = sign * (X.linear() * n_B);
    };
    lookup(b, 1.0);
    lookup(a, -1.0);
    if (n == 0) return raw;
    if (n == 2 && cand[0].dot(cand[1]) > 0.9) return (cand[0] + cand[1]).normalized();
    const Vec3* best = &cand[0];
    if (n == 2 && cand[1].dot(raw) > cand[0].dot(raw)) best = &cand[1];
    // A staircase tilts the box normal by up to 45° from the true surface; a lookup further
    // off than 60° found another surface (a point near an edge of the solid) and is not used.
    return best->dot(raw) > 0.5 ? *best : raw;
  }

  void read_forces() {
    for (std::size_t i = 0; i < contacts_.size() && i < feedback_.size(); ++i)
      contacts_[i].f_a_W = Vec3(feedback_[i].f1[0], feedback_[i].f1[1], feedback_[i].f1[2]);
  }

  WorldDesc desc_;
  Settings set_;
  dWorldID world_;
  dThreadingImplementationID threading_;
  dGeomID plane_ = nullptr;
  std::vector<std::vector<dGeomID>> geoms_;  // box parts per body id
  dJointGroupID contact_group_;
  std::vector<dBodyID> bodies_;
  std::vector<Vec3> com_;
  dJointID slider_[2] = {nullptr, nullptr};
  double q0_[2] = {0, 0};
  Vec3 axis_W_ = Vec3::UnitX();
  double motor_speed_ = 0, motor_force_ = 0;
  std::vector<Contact> contacts_;
  std::vector<dJointFeedback> feedback_;  // one per contact; ODE writes into them during the step
  // scratch of collide() and reduce(), kept so that a step allocates nothing
  std::vector<std::vector<Box6>> aabbs_;
  std::vector<Box6> body_box_;
  std::vector<std::size_t> near_i_, near_j_;
  std::vector<Pending> pending_, kept_;
  std::vector<Eigen::Matrix<double, 6, 1>> feature_;
  std::vector<double> dist_;
  std::vector<std::size_t> picked_;
};

class OdeEngine final : public Engine {
 public:
  std::map<std::string, std::string> default_settings() const override { return Settings::defaults(); }
  std::string narrow_phase() const override { return "ode dBox-dBox (multi-point manifold)"; }
  std::unique_ptr<World> build(const WorldDesc& d) const override {
    Settings check(d.settings);  // throws std::invalid_argument naming a bad setting
    (void)check;
    return std::make_unique<OdeWorld>(d);
  }
};

const char* const kCaps[] = {"box-parts", "stiction", "kinematic-base", "coupled-fingers", "contact-forces", nullptr};

}  // namespace

FINGERFORGE_PLUGIN(FF_PLUGIN_ENGINE, "ode", "0.1.0", "Open Dynamics Engine 0.16 (dWorldStep, box-part contacts)",
                   OdeEngine, kCaps)
