// The capture analysis (capture.hpp) against the grasps it predicts: the reach it gives along
// an axis is where the simulated sweep stops ending aligned, within one sweep step; an axis it
// says is not corrected leaves the part where it arrived. On the cube, whose imprint fingers
// have every feature the analysis reasons about: pinch (x), pocket walls across the pads (y,
// with 44 mm wide fingers; none with the 20 mm start fingers), a ledge along the approach axis
// (z: one side only, nothing below the part), and the flat pads' squeeze about the approach
// axis (thz). The tilts (thx, thy) are not held to it: its friction lever for turns is an
// estimate (docs/quality.md says by how much it is off there).
#include <gtest/gtest.h>

#include <cmath>

#include "fingerforge/capture.hpp"
#include "fingerforge/finger_design.hpp"
#include "fingerforge/meshes.hpp"
#include "fingerforge/registry.hpp"
#include "test_support.hpp"

using namespace ff;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180;

struct Cube {
  Scenario s = load_scenario(test::scenario("cube"));
  TriMesh object = load_solid(s.object.mesh, "object");
  std::shared_ptr<const GraspModel> model;
  explicit Cube(const ParamValues& v) {
    const FingerMethod m = load_finger_method(Registry::global(), s, "ifm");
    model = std::make_shared<const GraspModel>(compile_model(s, generate_fingers(m, s, object, v).pair, &object));
  }
};

const ParamValues kWide{{"width_left", 44}, {"width_right", 44}, {"depth", 4}, {"funnel_width", 4}, {"funnel_angle", 40}};

// The last offset (step, 2·step, … up to `range`, towards `sign`) up to which every grasp ends aligned.
double measured_reach(const GraspSimulator& sim, const Scenario& s, int axis, double sign, double step, double range) {
  double reach = 0;
  for (double d = step; d <= range + 1e-12; d += step) {
    Vec3 p = Vec3::Zero(), w = Vec3::Zero();
    (axis < 3 ? p : w)[axis % 3] = sign * d;
    if (sim.run(s.X_OT_nominal * offset_pose(p, w)).outcome != Outcome::Success) break;
    reach = d;
  }
  return reach;
}

}  // namespace

TEST(CaptureAgainstSweeps, CubeImprintFingersReachWhereTheSweepStopsAligning) {
  const Cube c(kWide);
  const CaptureAnalysis a = analyze_capture(*c.model);
  const auto engine = Registry::global().create<Engine>("ode");
  const GraspSimulator sim(*engine, c.model, {});
  struct Axis {
    int i;
    double step, range;
  };
  for (const Axis& ax : {Axis{0, 0.001, 0.004}, Axis{1, 0.0005, 0.003}, Axis{2, 0.0005, 0.003}, Axis{5, 4 * kDeg, 20 * kDeg}}) {
    const AxisCapture& p = a.axes[ax.i];
    for (double sign : {-1.0, 1.0}) {
      SCOPED_TRACE(p.axis + (sign > 0 ? "+" : "-"));
      const double predicted = sign > 0 ? p.reach_plus : p.reach_minus;
      const double measured = measured_reach(sim, c.s, ax.i, sign, ax.step, ax.range);
      // within one sweep step, and a part that ends within the alignment tolerance of an axis
      // the fingers do not correct (z below 1 mm) counts as aligned, not as pushed back
      const double tolerance = std::max(ax.step, p.angular ? 2 * kDeg : 0.001);
      EXPECT_NEAR(predicted, measured, tolerance) << p.reason;
    }
  }
  EXPECT_TRUE(a.axes[1].correctable);
  EXPECT_FALSE(a.axes[2].reach_minus > 0) << "nothing below the cube pushes it up in the fingers: " << a.axes[2].reason;
}

// The 20 mm start fingers see no edge of the cube's 30 mm face across the pads: the analysis
// says y is not corrected and why, and a grasp 2 mm off along y ends 2 mm off.
TEST(CaptureAgainstSweeps, NarrowPadsOnTheCubeDoNotCorrectYAndSayWhy) {
  const Cube c({});
  const CaptureAnalysis a = analyze_capture(*c.model);
  EXPECT_FALSE(a.axes[1].correctable) << a.axes[1].reason;
  EXPECT_NE(a.axes[1].reason.find("the finger faces span y -10.0 ... 10.0 mm"), std::string::npos) << a.axes[1].reason;
  const auto engine = Registry::global().create<Engine>("ode");
  const GraspSimulator sim(*engine, c.model, {});
  const GraspRecord r = sim.run(c.s.X_OT_nominal * offset_pose(Vec3(0, 0.002, 0), Vec3::Zero()));
  ASSERT_TRUE(r.held()) << r.reason;
  EXPECT_NEAR(r.error_mm, 2.0, 0.1);
}
