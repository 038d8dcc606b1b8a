// Finger generation: the printability checks, the pfo-openscad, ifm-imprint and pfo-ifm plugins on the
// paper's scenarios (start values and bounds), the imprint's geometry against hand-computed
// cut-outs, objects the scenarios do not contain (torus, gear), and clean refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "fingerforge/depth_image.hpp"
#include "fingerforge/sdk/error.hpp"
#include "fingerforge/finger_design.hpp"
#include "fingerforge/meshes.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/process.hpp"
#include "test_support.hpp"

using namespace ff;

namespace {

struct Case {
  Scenario s;
  TriMesh object;
  FingerMethod method;
};

Case setup(const std::filesystem::path& scenario, const std::string& method) {
  Case u{load_scenario(scenario), {}, {}};
  u.object = load_solid(u.s.object.mesh, "object");
  u.method = load_finger_method(Registry::global(), u.s, method);
  return u;
}

// The values at every parameter's min (or max); fixed ones stay at start.
ParamValues at_bound(const std::vector<ParamSpec>& specs, bool upper) {
  ParamValues v;
  for (const auto& p : specs)
    if (!p.fixed) v[p.name] = upper ? p.max : p.min;
  return v;
}

void expect_printable(const GeneratedFingers& g, const std::string& what) {
  for (const PrintCheck* c : {&g.left_check, &g.right_check}) {
    EXPECT_TRUE(c->topology.closed()) << what;
    EXPECT_TRUE(c->topology.consistently_oriented()) << what;
    EXPECT_EQ(c->topology.degenerate_triangles, 0u) << what;
    EXPECT_EQ(c->self_intersections, 0u) << what;
    EXPECT_GT(c->volume_m3, 0) << what;
  }
}

// Columns along x_F (the closing axis) of a mesh in the finger frame, on a given grid over
// (y_F, z_F), and a grid over a mesh's outline.
DepthImage columns_on(TriMesh m, const ColumnGrid& g) {
  for (Vec3& p : m.vertices) p = Vec3(p.y(), p.z(), p.x());
  return layered_depth_image(m, g);
}
ColumnGrid grid_over(const TriMesh& finger, double cell) {
  const Aabb b = bounding_box(finger);
  ColumnGrid g;
  g.dx = g.dy = cell;
  g.nx = static_cast<int>(std::ceil(b.size().y() / cell));
  g.ny = static_cast<int>(std::ceil(b.size().z() / cell));
  g.x0 = b.min.y() + cell / 2;
  g.y0 = b.min.z() + cell / 2;
  return g;
}

// Object columns along the finger's x_F, in the finger frame, and the finger's own columns.
struct Columns {
  DepthImage object, finger;
};
Columns columns(const TriMesh& finger, const TriMesh& object_F, double cell) {
  const ColumnGrid g = grid_over(finger, cell);
  return {columns_on(object_F, g), columns_on(finger, g)};
}

// The imprint pose computed from the fingers the imprint is cut into, independently of the
// generator: per finger the travel from open to first contact with the object at the nominal
// grasp (columns twice as fine as the imprint's), the object centred between the coupled
// fingers, then closed `depth` further.
struct ImprintPose {
  double contact[2] = {1, 1};
  double centre = 0, travel = 0;
  TriMesh object_open_F[2];  ///< the object at the nominal grasp, in each open finger's frame
  /// The object at the imprint pose in finger n's frame.
  TriMesh object_F(int n) const {
    TriMesh o = object_open_F[n];
    Pose X = Pose::Identity();
    X.translation() = Vec3(centre - contact[n] - travel, 0, 0);
    transform(o, X);
    return o;
  }
};
ImprintPose imprint_pose(const Scenario& s, const TriMesh& object, const FingerPair& body, double depth, double cell) {
  ImprintPose p;
  for (Side side : {Side::Left, Side::Right}) {
    const int n = side == Side::Left ? 0 : 1;
    p.object_open_F[n] = object;
    transform(p.object_open_F[n], X_TF_open(s, side).inverse() * s.X_OT_nominal.inverse());
    const Columns c = columns(body.mesh(side), p.object_open_F[n], cell / 2);
    for (std::size_t k = 0; k < c.finger.intervals.size(); ++k)
      for (const auto& [flo, fhi] : c.finger.intervals[k])
        for (const auto& [lo, hi] : c.object.intervals[k])
          if (lo >= fhi - 1e-9) p.contact[n] = std::min(p.contact[n], lo - fhi);
  }
  p.centre = 0.5 * (p.contact[0] + p.contact[1]);
  p.travel = p.centre + depth;
  return p;
}

// How the object sits against a finger, column by column: the deepest overlap of the two and
// the smallest gap in front of the finger.
struct Fit {
  double overlap = 0, gap = 1;
  double y_overlap = 0, z_overlap = 0;  ///< where the deepest overlap is (finger frame)
};
Fit fit(const TriMesh& finger, const TriMesh& object_F, double cell) {
  const Columns c = columns(finger, object_F, cell / 2);
  Fit f;
  for (std::size_t k = 0; k < c.finger.intervals.size(); ++k)
    for (const auto& [flo, fhi] : c.finger.intervals[k])
      for (const auto& [lo, hi] : c.object.intervals[k]) {
        if (const double o = std::min(fhi, hi) - std::max(flo, lo); o > f.overlap) {
          f.overlap = o;
          f.y_overlap = c.finger.grid.x(static_cast<int>(k) % c.finger.grid.nx);
          f.z_overlap = c.finger.grid.y(static_cast<int>(k) / c.finger.grid.nx);
        }
        if (lo >= fhi - 1e-4) f.gap = std::min(f.gap, lo - fhi);
      }
  return f;
}

}  // namespace

TEST(Printability, CountsSelfIntersectionsOfTwoCrossingBoxes) {
  TriMesh m = make_box_mesh(Vec3(0.01, 0.01, 0.01));
  EXPECT_EQ(count_self_intersections(m), 0u);
  Pose X = Pose::Identity();
  X.translation() = Vec3(0.005, 0.003, 0.002);
  append(m, make_box_mesh(Vec3(0.01, 0.01, 0.01), X));
  EXPECT_GT(count_self_intersections(m), 0u);
}

TEST(Printability, MinWallOfABlockAndOfASlottedBlock) {
  EXPECT_NEAR(min_wall_along_x(make_box_mesh(Vec3(0.005, 0.01, 0.02)), 0.0005), 0.010, 1e-9);
  EXPECT_NEAR(min_wall_along_x(make_cylinder_mesh(0.005, 0.05, 64), 0.0005), 0.010 * std::sqrt(1 - 0.9 * 0.9), 0.002);
}

// Both paper scenarios, one method: the start values, every parameter at its minimum, and
// every parameter at its maximum give printable fingers.
void expect_printable_at_start_and_bounds(const std::string& method) {
  for (const char* name : {"bracket", "heatshield"}) {
    Case u = setup(test::scenario(name), method);
    for (int which = 0; which < 3; ++which) {
      const ParamValues v = which == 0 ? ParamValues{} : at_bound(u.method.params, which == 2);
      const GeneratedFingers g = generate_fingers(u.method, u.s, u.object, v);
      expect_printable(g, std::string(name) + " " + method + " case " + std::to_string(which));
    }
  }
}

TEST(PfoOpenscad, BracketAndHeatshieldAtStartAndBoundsArePrintable) { expect_printable_at_start_and_bounds("pfo"); }

TEST(PfoOpenscad, ParametersReachTheScript) {
  Case u = setup(test::scenario("bracket"), "pfo");
  const auto a = generate_fingers(u.method, u.s, u.object, {{"diameter", 8}});
  const auto b = generate_fingers(u.method, u.s, u.object, {{"diameter", 12}});
  EXPECT_NEAR(bounding_box(a.pair.left).size().x(), 0.008, 1e-4);
  EXPECT_NEAR(bounding_box(b.pair.left).size().x(), 0.012, 1e-4);
  // the right finger's slot: deeper cut, less volume
  const auto c = generate_fingers(u.method, u.s, u.object, {{"cutdepth", 2}, {"cutangle", 80}});
  const auto d = generate_fingers(u.method, u.s, u.object, {{"cutdepth", 4}, {"cutangle", 80}});
  EXPECT_LT(signed_volume(d.pair.right), signed_volume(c.pair.right));
}

TEST(PfoOpenscad, FailingAndHangingScriptsAreRefusedNamingTheScript) {
  test::TempDir dir;
  Case u = setup(test::scenario("bracket"), "pfo");
  test::write_text(dir / "broken.scad", "cube(1) // missing semicolon\nsphere(;\n");
  test::set_section(u.s, "pfo.script", (dir / "broken.scad").string());
  try {
    generate_fingers(u.method, u.s, u.object, {});
    FAIL() << "a broken script was accepted";
  } catch (const InvalidDesign& e) {
    EXPECT_NE(std::string(e.what()).find("broken.scad"), std::string::npos) << e.what();
  }
  test::write_text(dir / "slow.scad", "minkowski() { sphere(5, $fn=120); rotate([10,20,30]) sphere(5, $fn=120); }\n");
  test::set_section(u.s, "pfo.script", (dir / "slow.scad").string());
  test::set_section(u.s, "pfo.timeout_s", "1");
  try {
    generate_fingers(u.method, u.s, u.object, {});
    FAIL() << "a hanging script was accepted";
  } catch (const InvalidDesign& e) {
    EXPECT_NE(std::string(e.what()).find("did not finish"), std::string::npos) << e.what();
  }
}

TEST(IfmImprint, BracketAndHeatshieldAtStartAndBoundsArePrintable) { expect_printable_at_start_and_bounds("ifm"); }

// The cube scenario: a 30 mm cube between 10 × 20 × 50 mm blocks, open gap 40 mm, so each
// finger touches after 5 mm; the tips sit 10 mm above the cube's base, so the cube covers the
// first 20 mm of each finger and its whole 20 mm width. With no clearance, funnel or smoothing
// the cut-out is exactly `depth` deep over exactly that area.
TEST(IfmImprint, CubeCutOutHasTheDepthAndExtentGiven) {
  Case u = setup(test::scenario("cube"), "ifm");
  const double cell = test::ifm_cell_m(u.s);
  const GeneratedFingers g = generate_fingers(
      u.method, u.s, u.object, {{"depth", 2}, {"clearance", 0}, {"funnel_width", 0}, {"smoothing", 0}});
  expect_printable(g, "cube");
  for (Side side : {Side::Left, Side::Right}) {
    const TriMesh& f = g.pair.mesh(side);
    EXPECT_NEAR(min_wall_along_x(f, cell), 0.008, cell);
    // along the finger (z_F), where the face is recessed
    TriMesh probe = f;
    double z_cut_min = 1, z_cut_max = -1, deepest = 0;
    const Columns c = columns(f, TriMesh{}, cell / 2);
    for (int j = 0; j < c.finger.grid.ny; ++j)
      for (int i = 0; i < c.finger.grid.nx; ++i)
        for (const auto& [lo, hi] : c.finger.at(i, j)) {
          const double recess = -hi;
          deepest = std::max(deepest, recess);
          if (recess > 0.001) {
            z_cut_min = std::min(z_cut_min, c.finger.grid.y(j));
            z_cut_max = std::max(z_cut_max, c.finger.grid.y(j));
          }
        }
    EXPECT_NEAR(deepest, 0.002, 1e-6) << to_string(side);
    EXPECT_NEAR(z_cut_max, 0.0, cell) << to_string(side);
    EXPECT_NEAR(z_cut_min, -0.020, cell) << to_string(side);
  }
}

// The object at the imprint pose (the nominal grasp with both fingers closed to first contact
// plus depth) lies in the cut-out: it does not enter the finger, and it touches within the
// clearance. Checked column by column along the closing axis on a grid twice as fine as the
// imprint's, for the bracket's internal grasp and the heatshield.
TEST(IfmImprint, ObjectAtTheImprintPoseSitsInTheCutOutWithoutIntersecting) {
  for (const char* name : {"cube", "bracket", "heatshield"}) {
    Case u = setup(test::scenario(name), "ifm");
    const double depth = 1.0e-3, clearance = 0.3e-3, cell = test::ifm_cell_m(u.s);
    const GeneratedFingers g = generate_fingers(u.method, u.s, u.object, {{"depth", 1.0}, {"clearance", 0.3}});
    const ImprintPose pose = imprint_pose(u.s, u.object, base_fingers(u.s), depth, cell);
    for (Side side : {Side::Left, Side::Right}) {
      const Fit f = fit(g.pair.mesh(side), pose.object_F(side == Side::Left ? 0 : 1), cell);
      // sampling between the imprint's nodes: at most the slope over half a node
      EXPECT_LT(f.overlap, 0.25e-3) << name << ' ' << to_string(side);
      EXPECT_LT(f.gap, clearance + cell) << name << ' ' << to_string(side);
    }
  }
}

TEST(IfmImprint, TorusAndGearFromStlGetValidFingers) {
  test::TempDir dir;
  // a torus (major 12, minor 5 mm) and a 12-tooth gear, written as STL by the test
  TriMesh torus;
  const int nu = 48, nv = 24;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
      torus.vertices.emplace_back((0.012 + 0.005 * std::cos(v)) * std::cos(u), (0.012 + 0.005 * std::cos(v)) * std::sin(u),
                                  0.005 * std::sin(v) + 0.005);
    }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const int a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv, d = i * nv + (j + 1) % nv;
      torus.triangles.push_back({a, b, c});
      torus.triangles.push_back({a, c, d});
    }
  if (signed_volume(torus) < 0) flip(torus);
  write_stl(dir / "torus.stl", torus);
  test::write_text(dir / "gear.scad",
                   "linear_extrude(12) union() { circle(r=11, $fn=60);"
                   " for (i=[0:11]) rotate(i*30) translate([10,-1.5]) square([4,3]); }");
  const ProcessResult r = run_process({"openscad", "-o", (dir / "gear.stl").string(), (dir / "gear.scad").string()}, 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* obj : {"torus.stl", "gear.stl"}) {
    test::write_text(dir / "s.yaml", std::string("name: t\nobject: {mesh: ") + obj + ", mass_g: 30}\n" +
                                         "gripper: {urdf: " + (test::source_dir() / "scenarios/common/parallel_gripper.urdf").string() +
                                         ", stroke_mm: 50, force_n: 30}\n"
                                         "fingers:\n  base:\n    left: {shape: block, size_mm: [10, 20, 40]}\n"
                                         "    right: {shape: round, diameter_mm: 10, length_mm: 40}\n  method: ifm\n"
                                         "grasp: {nominal: {xyz_mm: [0, 0, 10], rpy_deg: [180, 0, 0]}}\n");
    Case u = setup(dir / "s.yaml", "ifm");
    const GeneratedFingers g = generate_fingers(u.method, u.s, u.object, {{"depth", 1.5}});
    expect_printable(g, obj);
    EXPECT_LT(signed_volume(g.pair.left), 0.010 * 0.020 * 0.040) << obj;  // something was cut
  }
}

// The base's size as parameters: fixed at the scenario's base (the paper's fingers) unless the
// scenario gives bounds (the bracket's do not; the cube's free the widths). On the cube (30 mm,
// blocks 10 x 20 x 50, tips 10 mm above its base) a
// 40 mm wide right finger standing 2 mm forward, imprinted 2 mm deep without clearance, funnel or
// smoothing: the right block is 40 x 50 x 12 mm less a 30 x 20 x 2 mm pocket (the cube's whole
// face now lies under it, with walls at its edges); the left is 20 x 50 x 12 less 20 x 20 x 2.
TEST(IfmImprint, BaseWidthAndStandoffAreFixedUnlessTheScenarioFreesThem) {
  {
    Case b = setup(test::scenario("bracket"), "ifm");
    std::map<std::string, ParamSpec> spec;
    for (const ParamSpec& p : b.method.params) spec[p.name] = p;
    EXPECT_EQ(spec.count("width_left"), 0u);  // the round finger has no width of its own
    ASSERT_EQ(spec.count("width_right"), 1u);
    EXPECT_TRUE(spec["width_right"].fixed);
    EXPECT_EQ(spec["width_right"].start, 10.0);
    EXPECT_TRUE(spec["standoff"].fixed);
    EXPECT_EQ(spec["standoff"].start, 0.0);
    EXPECT_THROW(generate_fingers(b.method, b.s, b.object, {{"width_right", 20}}), InvalidDesign);
  }
  Case u = setup(test::scenario("cube"), "ifm");
  for (const ParamSpec& p : u.method.params)
    if (p.name == "width_left") {
      EXPECT_FALSE(p.fixed);  // the cube's scenario frees it
    }

  test::set_section(u.s, "ifm.parameters.width_right_mm", "{start: 20, min: 20, max: 44}");
  test::set_section(u.s, "ifm.parameters.standoff_mm", "{start: 0, min: 0, max: 3}");
  u.method = load_finger_method(Registry::global(), u.s, "ifm");
  const GeneratedFingers g = generate_fingers(u.method, u.s, u.object,
                                              {{"width_right", 40}, {"standoff", 2}, {"depth", 2}, {"clearance", 0}, {"funnel_width", 0}, {"smoothing", 0}});
  expect_printable(g, "cube, wide right finger");
  const Aabb left = bounding_box(g.pair.left), right = bounding_box(g.pair.right);
  EXPECT_NEAR(right.size().y(), 0.040, 1e-9);
  EXPECT_NEAR(left.size().y(), 0.020, 1e-9);
  EXPECT_NEAR(right.max.x(), 0.002, 1e-9);  // the face 2 mm forward of the jaw's face plane
  EXPECT_NEAR(left.max.x(), 0.002, 1e-9);
  EXPECT_NEAR(right.size().x(), 0.012, 1e-9);
  EXPECT_NEAR(signed_volume(g.pair.right) * 1e9, 40 * 50 * 12 - 30 * 20 * 2, 0.03 * 1200);
  EXPECT_NEAR(signed_volume(g.pair.left) * 1e9, 20 * 50 * 12 - 20 * 20 * 2, 0.03 * 800);
}

TEST(IfmImprint, InvalidParametersAreRefusedCleanly) {
  Case u = setup(test::scenario("bracket"), "ifm");
  EXPECT_THROW(generate_fingers(u.method, u.s, u.object, {{"depth", 2.5}}), InvalidDesign);      // above the scenario's bound
  EXPECT_THROW(generate_fingers(u.method, u.s, u.object, {{"depth", NAN}}), InvalidDesign);      // not a number
  EXPECT_THROW(generate_fingers(u.method, u.s, u.object, {{"cut_left", 0}}), InvalidDesign);     // fixed
  EXPECT_THROW(generate_fingers(u.method, u.s, u.object, {{"dpeth", 1}}), InputError);           // typo
  // a wall thinner than printable: the block is 10 mm thick, its bead cut 2 + 2 + 2 mm deep
  u.s.fingers.min_wall_m = 0.006;
  try {
    generate_fingers(u.method, u.s, u.object, {{"depth", 2}, {"clearance", 2}});
    FAIL() << "a too thin wall was accepted";
  } catch (const InvalidDesign& e) {
    EXPECT_NE(std::string(e.what()).find("printable minimum"), std::string::npos) << e.what();
  }
}

// pfo-ifm (co-design): the PFO script's body with the object imprinted into it.

// At the start values, and with either part (the body's parameters, the imprint's) at all its
// lower or all its upper bounds, the fingers are printable, except one design the gripper cannot
// close on: the bracket's PFO slot takes the bead 1 mm deeper than the IFM base block, so its
// imprint pose at the deepest imprint (2 mm) needs 21 mm of the 20 mm stroke — refused by name.
TEST(PfoIfm, BracketAndHeatshieldAtStartAndEitherPartsBoundsArePrintable) {
  for (const char* name : {"bracket", "heatshield"}) {
    Case u = setup(test::scenario(name), "pfo-ifm");
    std::set<std::string> body;
    for (const ParamSpec& p : setup(test::scenario(name), "pfo").method.params) body.insert(p.name);
    for (int which = 0; which < 5; ++which) {
      const bool upper = which % 2 == 0, of_body = which <= 2;
      ParamValues v;
      if (which > 0)
        for (const auto& [k, x] : at_bound(u.method.params, upper))
          if (body.count(k) == static_cast<std::size_t>(of_body)) v[k] = x;
      const std::string what = std::string(name) + " case " + std::to_string(which);
      if (std::string(name) == "bracket" && which == 4) {
        try {
          generate_fingers(u.method, u.s, u.object, v);
          ADD_FAILURE() << what << ": the imprint pose beyond the stroke was accepted";
        } catch (const InvalidDesign& e) {
          EXPECT_NE(std::string(e.what()).find("mm of stroke"), std::string::npos) << e.what();
        }
        continue;
      }
      expect_printable(generate_fingers(u.method, u.s, u.object, v), what);
    }
  }
}

// The combined finger is the PFO body less the imprint. Against the body the script draws with
// the same values, column by column along the closing axis on a grid twice as fine as the
// imprint's: the object at the imprint pose (computed here from that body) enters the body by
// about the depth but not the combined finger, and touches the latter within the clearance;
// every column of the combined finger lies inside the body's; and where no object lies within
// clearance + funnel + two nodes across the closing axis, the body is untouched.
TEST(PfoIfm, CombinedFingersAreTheImprintCutIntoThePfoBody) {
  for (const char* name : {"bracket", "heatshield"}) {
    Case co = setup(test::scenario(name), "pfo-ifm");
    Case pfo = setup(test::scenario(name), "pfo");
    const double depth = 1.0e-3, clearance = 0.3e-3, funnel = 1.0e-3, cell = test::ifm_cell_m(co.s);
    const GeneratedFingers g =
        generate_fingers(co.method, co.s, co.object, {{"depth", 1.0}, {"clearance", 0.3}, {"funnel_width", 1.0}});
    const GeneratedFingers body = generate_fingers(pfo.method, pfo.s, pfo.object, {});
    expect_printable(g, name);
    const ImprintPose pose = imprint_pose(co.s, co.object, body.pair, depth, cell);
    for (Side side : {Side::Left, Side::Right}) {
      const int n = side == Side::Left ? 0 : 1;
      const std::string what = std::string(name) + ' ' + to_string(side);
      const TriMesh object_F = pose.object_F(n);
      EXPECT_GT(fit(body.pair.mesh(side), object_F, cell).overlap, depth / 2) << what;  // the body needed the cut
      const Fit f = fit(g.pair.mesh(side), object_F, cell);
      EXPECT_LT(f.overlap, 0.25e-3) << what << " at y " << f.y_overlap << ", z " << f.z_overlap;  // as for IFM
      EXPECT_LT(f.gap, clearance + cell) << what;

      const double h = cell / 2;
      const ColumnGrid grid = grid_over(body.pair.mesh(side), h);
      const DepthImage in_body = columns_on(body.pair.mesh(side), grid), in_co = columns_on(g.pair.mesh(side), grid),
                       in_object = columns_on(object_F, grid);
      const int reach = static_cast<int>(std::ceil((clearance + funnel) / h)) + 4;
      // The boolean collapses sliver edges below 20 µm (solid_boolean.hpp): a vertex may move by that.
      const double tol = 2e-5;
      int untouched = 0, near = 0;
      double outside = 0;  // deepest material outside the body
      for (int j = 0; j < grid.ny; ++j)
        for (int i = 0; i < grid.nx; ++i) {
          for (const auto& [lo, hi] : in_co.at(i, j)) {
            double best = 1;
            for (const auto& [blo, bhi] : in_body.at(i, j)) best = std::min(best, std::max({0.0, blo - lo, hi - bhi}));
            outside = std::max(outside, best);
          }
          bool object_near = false;
          for (int dj = -reach; dj <= reach && !object_near; ++dj)
            for (int di = -reach; di <= reach && !object_near; ++di) {
              const int ii = i + di, jj = j + dj;
              object_near = ii >= 0 && jj >= 0 && ii < grid.nx && jj < grid.ny && !in_object.at(ii, jj).empty();
            }
          if (object_near) {
            ++near;
            continue;
          }
          ++untouched;
          const auto &a = in_body.at(i, j), &b = in_co.at(i, j);
          ASSERT_EQ(a.size(), b.size()) << what << " at y " << grid.x(i) << ", z " << grid.y(j);
          for (std::size_t q = 0; q < a.size(); ++q) {
            EXPECT_NEAR(a[q].first, b[q].first, tol) << what << " at y " << grid.x(i) << ", z " << grid.y(j);
            EXPECT_NEAR(a[q].second, b[q].second, tol) << what << " at y " << grid.x(i) << ", z " << grid.y(j);
          }
        }
      EXPECT_LT(outside, tol) << what << ": material outside the body";
      EXPECT_GT(near, 0) << what;
      EXPECT_GT(untouched, 0) << what;
    }
  }
}

// One design space: the body's parameters (fingers.pfo) and the imprint's (fingers.ifm, with the
// scenario's bounds), each part held by `fixed` from the scenario; a name in both is refused, as
// is a scenario without a PFO script.
TEST(PfoIfm, ParametersAreTheBodysAndTheImprintsWithTheScenariosBoundsAndFixes) {
  Case u = setup(test::scenario("bracket"), "pfo-ifm");
  std::vector<std::string> names;
  for (const ParamSpec& p : u.method.params) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"diameter", "width", "cutwidth", "cutdepth", "cutangle", "depth", "clearance",
                                              "funnel_angle", "funnel_width", "smoothing", "cut_left", "cut_right"}));
  EXPECT_EQ(u.method.params[5].max, 2.0);  // the scenario's bound on the imprint depth

  test::set_section(u.s, "pfo.parameters.diameter_mm", "{start: 8, fixed: true}");  // the body held
  test::set_section(u.s, "ifm.parameters.funnel_width_mm", "{start: 0, fixed: true}");  // no funnel, held
  const FingerMethod held = load_finger_method(Registry::global(), u.s, "pfo-ifm");
  EXPECT_TRUE(held.params[0].fixed);
  EXPECT_TRUE(held.params[8].fixed);
  const GeneratedFingers g = generate_fingers(held, u.s, u.object, {{"depth", 0.5}, {"cutdepth", 3}});
  EXPECT_NEAR(bounding_box(g.pair.left).size().x(), 0.008, 1e-4);  // the held diameter reached the script
  EXPECT_EQ(g.pair.params.at("funnel_width"), 0.0);
  EXPECT_EQ(g.pair.params.at("depth"), 0.5);
  EXPECT_THROW(generate_fingers(held, u.s, u.object, {{"diameter", 10}}), InvalidDesign);
  EXPECT_THROW(generate_fingers(held, u.s, u.object, {{"funnel_width", 1}}), InvalidDesign);

  test::set_section(u.s, "pfo.parameters.depth_mm", "{start: 1, min: 0, max: 2}");
  try {
    load_finger_method(Registry::global(), u.s, "pfo-ifm");
    FAIL() << "a parameter name in both parts was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'depth' is also a parameter of the imprint"), std::string::npos) << e.what();
  }
  u.s.fingers.sections.erase("pfo");
  EXPECT_THROW(load_finger_method(Registry::global(), u.s, "pfo-ifm"), InputError);
}

// Core reads no plugin's section: every key under `fingers` that is not core's goes to the
// fingers plugin of that name or alias, which checks it at load with the file, line and column.
// The bracket scenario edited one line at a time (its file kept, so relative paths resolve).
TEST(PluginSections, AreCheckedByTheirPluginWithFileLineAndColumn) {
  const std::filesystem::path file = test::scenario("bracket");
  const std::string text = read_file(file);
  auto error_of = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    std::string edited = text;
    edited.replace(at, from.size(), to);
    try {
      check_finger_sections(parse_scenario(edited, file), Registry::global());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string f = file.string() + ":";
  EXPECT_EQ(error_of("    script: pfo.scad\n", "    script: pfo.scad\n    timeout: 5\n"),
            f + "28:14: fingers.pfo.timeout: unknown key; expected one of: parameters, script, timeout_s");
  EXPECT_EQ(error_of("    script: pfo.scad\n", "    script: pfo.stl\n"),
            f + "27:13: fingers.pfo.script: 'pfo.stl' has extension '.stl'; one of .scad was expected");
  EXPECT_EQ(error_of("diameter_mm: {start: 10, min: 6, max: 14}", "diameter_mm: {start: 10, min: 16, max: 14}"),
            f + "29:37: fingers.pfo.parameters.diameter_mm.min: min is greater than max");
  EXPECT_EQ(error_of("    cell_mm: 0.5", "    cell_mm: 50"),
            f + "35:14: fingers.ifm.cell_mm: 50 is out of range; a value in [0.05, 5] was expected");
  const std::string unknown = error_of("  pfo:\n", "  pfoo:\n");
  EXPECT_EQ(unknown.rfind(f + "27:5: fingers.pfoo: unknown key; expected one of: base, tcp_depth_mm", 0), 0u) << unknown;
  EXPECT_NE(unknown.find("pfo-openscad (also pfo)"), std::string::npos) << unknown;  // the plugins' names and aliases
  // a section may be written under the plugin's name as well as its alias, not under both
  EXPECT_EQ(error_of("  pfo:\n", "  pfo-openscad:\n"), "(accepted)");
  const Scenario by_name = parse_scenario(text.substr(0, text.find("  pfo:\n")) + "  pfo-openscad:\n" +
                                              text.substr(text.find("  pfo:\n") + 7),
                                          file);
  EXPECT_EQ(load_finger_method(Registry::global(), by_name, "pfo").params.size(), 5u);
  Scenario both = load_scenario(file);
  both.fingers.sections["pfo-openscad"] = both.fingers.sections.at("pfo");
  EXPECT_THROW(check_finger_sections(both, Registry::global()), InputError);
  // and the scenario as written passes
  EXPECT_NO_THROW(check_finger_sections(load_scenario(file), Registry::global()));
}
