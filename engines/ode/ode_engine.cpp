// The ODE engine. Contact strategy (measured, see docs/engines.md): every solid arrives as a
// set of boxes from core, collided with ODE's dBox–dBox routine, which returns a multi-point
// manifold (up to max_contacts points per pair); contacts are dContactApprox1 friction
// pyramids with μ as a coefficient. The world is stepped with dWorldStep (the direct solver):
// with QuickStep the pinched object and both fingers drift sideways together, and QuickStep
// reorders constraints with ODE's global random generator, which would make results depend on
// the thread schedule.
#include <ode/ode.h>

#include <cstdarg>
#include <cstdio>

#include <deque>
#include <map>
#include <mutex>
#include <stdexcept>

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
    space_ = dHashSpaceCreate(nullptr);
    contact_group_ = dJointGroupCreate(0);
    dWorldSetGravity(world_, d.gravity_W.x(), d.gravity_W.y(), d.gravity_W.z());
    dWorldSetERP(world_, set_.erp);
    dWorldSetCFM(world_, set_.cfm);
    dWorldSetContactSurfaceLayer(world_, set_.surface_layer_m);
    dWorldSetAutoDisableFlag(world_, 0);
    if (d.ground_plane) {
      dGeomID g = dCreatePlane(space_, 0, 0, 1, d.ground_z_m);
      dGeomSetData(g, reinterpret_cast<void*>(std::intptr_t{0}));  // id −1 encoded as 0
    }
    bodies_.resize(d.bodies.size(), nullptr);
    com_.resize(d.bodies.size(), Vec3::Zero());
    for (std::size_t i = 0; i < d.bodies.size(); ++i) add_body(static_cast<int>(i), d.bodies[i]);
    if (d.base >= 0) add_gripper();
  }
  ~OdeWorld() override {
    dJointGroupDestroy(contact_group_);
    dSpaceDestroy(space_);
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
    collide(true);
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
  static int id_of(dGeomID g) { return static_cast<int>(reinterpret_cast<std::intptr_t>(dGeomGetData(g))) - 1; }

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
      dGeomID g = dCreateBox(space_, size.x(), size.y(), size.z());
      dGeomSetData(g, reinterpret_cast<void*>(static_cast<std::intptr_t>(id + 1)));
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

  void collide(bool make_joints) {
    contacts_.clear();
    feedback_.clear();
    for (auto& [key, list] : pending_) list.clear();
    dSpaceCollide(space_, this, &OdeWorld::near_callback);
    // Pairs in a fixed order (by body ids), so joint order, and so the solution, never depends
    // on the space's internal order.
    for (auto& [key, list] : pending_) {
      if (list.empty()) continue;
      reduce(list, static_cast<std::size_t>(set_.max_contacts_per_pair));
      for (const Pending& c : list) add_joint(c, make_joints);
    }
  }

  struct Pending {
    dContactGeom geom;
    int id1, id2;
    dBodyID b1, b2;
  };

  // Keeps at most k contacts of one body pair: the deepest first, then repeatedly the one
  // farthest (in position, and in normal direction scaled to 10 mm) from those kept. Staircase
  // parts touching each other make dozens of redundant points; a direct LCP solve grows with
  // the cube of their number and degenerates on near-duplicates ("LCP internal error").
  static void reduce(std::vector<Pending>& list, std::size_t k) {
    if (list.size() <= k) return;
    auto feature = [](const Pending& p) {
      Eigen::Matrix<double, 6, 1> f;
      f << p.geom.pos[0], p.geom.pos[1], p.geom.pos[2], 0.01 * p.geom.normal[0], 0.01 * p.geom.normal[1],
          0.01 * p.geom.normal[2];
      return f;
    };
    std::size_t best = 0;
    for (std::size_t i = 1; i < list.size(); ++i)
      if (list[i].geom.depth > list[best].geom.depth) best = i;
    std::vector<Pending> kept{list[best]};
    std::vector<double> dist(list.size(), 1e300);
    std::vector<char> used(list.size(), 0);
    used[best] = 1;
    while (kept.size() < k) {
      const auto fk = feature(kept.back());
      std::size_t far = list.size();
      for (std::size_t i = 0; i < list.size(); ++i) {
        if (used[i]) continue;
        dist[i] = std::min(dist[i], (feature(list[i]) - fk).squaredNorm());
        if (far == list.size() || dist[i] > dist[far]) far = i;
      }
      if (far == list.size()) break;
      used[far] = 1;
      kept.push_back(list[far]);
    }
    list = std::move(kept);
  }

  static void near_callback(void* data, dGeomID g1, dGeomID g2) {
    auto* self = static_cast<OdeWorld*>(data);
    dBodyID b1 = dGeomGetBody(g1), b2 = dGeomGetBody(g2);
    if (!b1 && !b2) return;  // static against static
    if (b1 && b2 && dAreConnected(b1, b2)) return;  // a finger and the base it slides on
    const int id1 = id_of(g1), id2 = id_of(g2);
    if (id1 == id2) return;
    self->add_contacts(g1, g2, id1, id2, b1, b2);
  }

  void add_contacts(dGeomID g1, dGeomID g2, int id1, int id2, dBodyID b1, dBodyID b2) {
    dContactGeom cg[64];
    const int n = dCollide(g1, g2, set_.max_contacts, cg, sizeof(dContactGeom));
    if (n <= 0) return;
    // file under the ordered body pair; flip the normal when swapping so it still points into the first
    const bool swap = id1 > id2;
    auto& list = pending_[swap ? std::make_pair(id2, id1) : std::make_pair(id1, id2)];
    for (int i = 0; i < n; ++i) {
      Pending p{cg[i], id1, id2, b1, b2};
      if (swap) {
        std::swap(p.id1, p.id2);
        std::swap(p.b1, p.b2);
        std::swap(p.geom.g1, p.geom.g2);
        for (int a = 0; a < 3; ++a) p.geom.normal[a] = -p.geom.normal[a];
      }
      list.push_back(p);
    }
  }

  void add_joint(const Pending& pc, bool make_joints) {
    const dContactGeom& g = pc.geom;
    const int id1 = pc.id1, id2 = pc.id2;
    dBodyID b1 = pc.b1, b2 = pc.b2;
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
      if (!make_joints || (!dyn1 && !dyn2)) {
        feedback_.emplace_back();
        return;
      }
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
      feedback_.emplace_back();
      dJointSetFeedback(j, &feedback_.back());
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
  dSpaceID space_;
  dJointGroupID contact_group_;
  std::vector<dBodyID> bodies_;
  std::vector<Vec3> com_;
  dJointID slider_[2] = {nullptr, nullptr};
  double q0_[2] = {0, 0};
  Vec3 axis_W_ = Vec3::UnitX();
  double motor_speed_ = 0, motor_force_ = 0;
  std::vector<Contact> contacts_;
  std::deque<dJointFeedback> feedback_;  // stable addresses: ODE writes into them during the step
  std::map<std::pair<int, int>, std::vector<Pending>> pending_;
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
