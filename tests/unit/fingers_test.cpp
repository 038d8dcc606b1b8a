// Finger generation: the printability checks, the pfo-openscad and ifm-imprint plugins on the
// paper's scenarios (start values and bounds), the imprint's geometry against hand-computed
// cut-outs, objects the scenarios do not contain (torus, gear), and clean refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fingerforge/depth_image.hpp"
#include "fingerforge/error.hpp"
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

// Object columns along the finger's x_F, in the finger frame, and the finger's own columns.
struct Columns {
  DepthImage object, finger;
};
Columns columns(const TriMesh& finger, TriMesh object_F, double cell) {
  TriMesh f = finger;
  for (Vec3& p : f.vertices) p = Vec3(p.y(), p.z(), p.x());
  for (Vec3& p : object_F.vertices) p = Vec3(p.y(), p.z(), p.x());
  const Aabb b = bounding_box(f);
  ColumnGrid g;
  g.dx = g.dy = cell;
  g.nx = static_cast<int>(std::ceil(b.size().x() / cell));
  g.ny = static_cast<int>(std::ceil(b.size().y() / cell));
  g.x0 = b.min.x() + cell / 2;
  g.y0 = b.min.y() + cell / 2;
  return {layered_depth_image(object_F, g), layered_depth_image(f, g)};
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
  u.s.fingers.pfo->script = dir / "broken.scad";
  try {
    generate_fingers(u.method, u.s, u.object, {});
    FAIL() << "a broken script was accepted";
  } catch (const InvalidDesign& e) {
    EXPECT_NE(std::string(e.what()).find("broken.scad"), std::string::npos) << e.what();
  }
  test::write_text(dir / "slow.scad", "minkowski() { sphere(5, $fn=120); rotate([10,20,30]) sphere(5, $fn=120); }\n");
  u.s.fingers.pfo->script = dir / "slow.scad";
  u.s.fingers.pfo->timeout_s = 1;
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
  const double cell = u.s.fingers.ifm.cell_m;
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
    const double depth = 1.0e-3, clearance = 0.3e-3, cell = u.s.fingers.ifm.cell_m;
    const GeneratedFingers g = generate_fingers(u.method, u.s, u.object, {{"depth", 1.0}, {"clearance", 0.3}});
    // first contact of the base shapes, from the same columns: the travel to the imprint pose
    double contact[2];
    TriMesh obj_F[2];
    const FingerPair base = base_fingers(u.s);
    for (Side side : {Side::Left, Side::Right}) {
      const int n = side == Side::Left ? 0 : 1;
      obj_F[n] = u.object;
      transform(obj_F[n], X_TF_open(u.s, side).inverse() * u.s.X_OT_nominal.inverse());
      const Columns c = columns(base.mesh(side), obj_F[n], cell / 2);
      contact[n] = 1;
      for (std::size_t k = 0; k < c.finger.intervals.size(); ++k)
        for (const auto& [flo, fhi] : c.finger.intervals[k])
          for (const auto& [lo, hi] : c.object.intervals[k])
            if (lo >= fhi - 1e-9) contact[n] = std::min(contact[n], lo - fhi);
    }
    const double centre = 0.5 * (contact[0] + contact[1]), travel = centre + depth;
    for (Side side : {Side::Left, Side::Right}) {
      const int n = side == Side::Left ? 0 : 1;
      TriMesh o = obj_F[n];
      Pose X = Pose::Identity();
      X.translation() = Vec3(centre - contact[n] - travel, 0, 0);  // centred, then closed by travel
      transform(o, X);
      const Columns c = columns(g.pair.mesh(side), o, cell / 2);
      double overlap = 0, gap = 1;
      for (std::size_t k = 0; k < c.finger.intervals.size(); ++k)
        for (const auto& [flo, fhi] : c.finger.intervals[k])
          for (const auto& [lo, hi] : c.object.intervals[k]) {
            overlap = std::max(overlap, std::min(fhi, hi) - std::max(flo, lo));
            if (lo >= fhi - 1e-4) gap = std::min(gap, lo - fhi);
          }
      // sampling between the imprint's nodes: at most the slope over half a node
      EXPECT_LT(overlap, 0.25e-3) << name << ' ' << to_string(side);
      EXPECT_LT(gap, clearance + cell) << name << ' ' << to_string(side);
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
