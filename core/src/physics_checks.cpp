#include "fingerforge/physics_checks.hpp"

#include <cmath>

#include "fingerforge/field_contacts.hpp"
#include "fingerforge/sdk/number_text.hpp"

namespace ff {
namespace {

constexpr double kG = 9.81, kMu = 0.4, kSide = 0.03, kMass = 0.05, kDt = 0.001;

// A plane slab's field is linear, which trilinear interpolation reproduces at any voxel: a
// coarse one keeps a 0.6 m slab small.
std::shared_ptr<const SolidField> slab_field() {
  FieldSettings f;
  f.voxel_m = 0.001;
  f.sample_spacing_m = 0.002;
  return cached_solid_field(make_box_mesh(Vec3(0.3, 0.03, 0.005), make_pose(Vec3(0.25, 0, -0.005), Vec3::Zero())), f);
}

// A slab tilted by theta about y with its top face through the origin, and the cube on it
// (or, without the slab, the cube alone in free fall).
ModelDesc scene(double theta, bool slab, const std::map<std::string, std::string>& settings) {
  ModelDesc d;
  d.time_step_s = kDt;
  d.gravity_W = Vec3(0, 0, -kG);
  d.material = {kMu, kMu, kMu, 0};
  d.settings = settings;
  const Mat3 R = Eigen::AngleAxisd(theta, Vec3::UnitY()).toRotationMatrix();
  BodyDesc f;
  f.name = "fixture";
  f.role = BodyRole::Fixture;
  f.dynamic = false;
  f.X_WB.linear() = R;
  d.bodies.push_back(f);
  BodyDesc c;
  c.name = "object";
  c.mass_kg = kMass;
  c.I_Bcm = Mat3::Identity() * kMass * kSide * kSide / 6;
  c.X_WB.linear() = R;
  c.X_WB.translation() = R * Vec3(0.05, 0, kSide / 2);
  d.bodies.push_back(c);
  d.contact_model = contact_model_for(d, {slab ? slab_field() : nullptr, cached_solid_field(make_box_mesh(Vec3::Constant(kSide / 2)), FieldSettings{})});
  return d;
}

struct Run {
  Vec3 displacement;       // at the end
  Vec3 displacement_half;  // half way
  double max_depth = 0;
};
Run run(const Engine& e, const ModelDesc& d, double seconds) {
  auto w = e.build(d);
  const Vec3 p0 = w->body_state(1).X_WB.translation();
  Run r;
  const long n = std::lround(seconds / kDt);
  for (long i = 0; i < n; ++i) {
    w->step();
    if (i > 100)
      for (const Contact& c : w->contacts()) r.max_depth = std::max(r.max_depth, c.depth_m);
    if (i + 1 == n / 2) r.displacement_half = w->body_state(1).X_WB.translation() - p0;
  }
  r.displacement = w->body_state(1).X_WB.translation() - p0;
  return r;
}

}  // namespace

std::vector<PhysicsCheck> analytic_checks(const Engine& engine, const std::map<std::string, std::string>& settings,
                                          bool stiction) {
  std::vector<PhysicsCheck> out;
  const double theta_star = std::atan(kMu), three = 3 * 3.14159265358979323846 / 180;
  {
    const Run r = run(engine, scene(0, true, settings), 1.0);
    out.push_back({"rest 1 s: drift", r.displacement.norm() * 1e3, 0, 1.0, "mm"});
    out.push_back({"rest: penetration", r.max_depth * 1e3, 0, 0.5, "mm"});
  }
  if (stiction) {
    const double th = theta_star - three;
    const Run r = run(engine, scene(th, true, settings), 1.0);
    out.push_back({"incline θ*−3° (18.8°) 1 s: slide", r.displacement.norm() * 1e3, 0, 1.0, "mm"});
  } else {
    // Regularized friction creeps at v = vt·tanθ/μ (μ·N·v/vt balancing the slope), measured
    // between 0.5 s and 1 s, after the transient.
    const double th = theta_star - three;
    const double vt = engine.friction_transition_velocity_m_s(settings);  // the engine's own setting, whatever its name
    const Run r = run(engine, scene(th, true, settings), 1.0);
    const double v = (r.displacement.norm() - r.displacement_half.norm()) / 0.5, v_exp = vt * std::tan(th) / kMu;
    out.push_back({"incline θ*−3° (18.8°): creep speed vt·tanθ/μ", v * 1e3, v_exp * 1e3, 0.3 * v_exp * 1e3, "mm/s"});
  }
  {
    const double th = theta_star + three, T = 1.0;
    const Run r = run(engine, scene(th, true, settings), T);
    const double a_exp = kG * (std::sin(th) - kMu * std::cos(th));
    const double a = 2 * r.displacement.norm() / (T * T);
    out.push_back({"incline θ*+3° (24.8°): acceleration", a, a_exp, 0.15 * a_exp, "m/s²"});
  }
  {
    const double T = 0.5;
    const Run r = run(engine, scene(0, false, settings), T);
    const double drop = -r.displacement.z(), exp = 0.5 * kG * T * T;
    out.push_back({"free fall 0.5 s: drop", drop * 1e3, exp * 1e3, 0.01 * exp * 1e3, "mm"});
  }
  return out;
}

}  // namespace ff
