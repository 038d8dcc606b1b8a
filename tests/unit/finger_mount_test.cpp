// The mounting interface on a finger: holes where the preset says (within 0.05 mm, measured on
// the mounted mesh by rays and a circle fit, not from the code's own hole list), through or blind
// as they should be, the wall around them as the geometry gives it, and bad interfaces refused.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fingerforge/finger_mount.hpp"
#include "fingerforge/sdk/fingers.hpp"
#include "fingerforge/gripper_preset.hpp"
#include "fingerforge/mesh.hpp"
#include "fingerforge/printability.hpp"
#include "test_support.hpp"

namespace ff {
namespace {

// A 10 x 20 x 50 mm block finger in its finger frame: x ∈ [−10, 0], y ∈ [−10, 10], z ∈ [−50, 0].
TriMesh block_finger() { return make_box_mesh(Vec3(0.005, 0.01, 0.025), Pose(Eigen::Translation3d(-0.005, 0, -0.025))); }
constexpr double kMountZ = -0.05;

struct Circle {
  double x = 0, y = 0, r = 0;
};
// Least-squares circle (Kåsa) through the points where radial rays from a guessed centre meet the
// hole's wall at height z: the centre and radius of the hole as the mesh has it.
Circle fit_hole(const TriMesh& m, double gx, double gy, double z) {
  Eigen::MatrixXd A(72, 3);
  Eigen::VectorXd b(72);
  for (int k = 0; k < 72; ++k) {
    const double a = 2 * std::numbers::pi * k / 72 + 0.007;
    const Vec3 d(std::cos(a), std::sin(a), 0);
    const double t = ray_hit_distance(m, Vec3(gx, gy, z), d);
    EXPECT_TRUE(std::isfinite(t));
    const double px = gx + t * d.x(), py = gy + t * d.y();
    A.row(k) << px, py, 1;
    b(k) = px * px + py * py;
  }
  const Eigen::Vector3d c = A.colPivHouseholderQr().solve(b);
  Circle out;
  out.x = c(0) / 2, out.y = c(1) / 2;
  out.r = std::sqrt(c(2) + out.x * out.x + out.y * out.y);
  return out;
}

GripperPreset custom_preset() { return load_gripper_preset(test::source_dir() / "scenarios/grippers/custom.yaml"); }

TEST(FingerMount, HolesAreWhereThePresetSays) {
  const GripperPreset p = custom_preset();
  ASSERT_TRUE(p.mount);
  const MountInterface& m = *p.mount;
  const TriMesh mounted = mount_finger(block_finger(), kMountZ, m);
  const PrintCheck c = check_printable(mounted, 0.0005);
  EXPECT_TRUE(c.topology.closed());
  EXPECT_TRUE(c.topology.consistently_oriented());
  EXPECT_EQ(c.self_intersections, 0u);
  // the preset's numbers, as written in custom.yaml (mm): screws at (−18, ∓8), Ø 4.5, counterbore
  // Ø 8 × 4.5 in an 8 mm flange; dowels Ø 4 × 6 at (−24, 0) and (−4, 12)
  const double holes[2][2] = {{-0.018, -0.008}, {-0.018, 0.008}};
  for (const auto& h : holes) {
    const Circle through = fit_hole(mounted, h[0] + 0.0003, h[1] - 0.0002, kMountZ + 0.002);  // below the counterbore
    EXPECT_NEAR(through.x, h[0], 5e-5);
    EXPECT_NEAR(through.y, h[1], 5e-5);
    EXPECT_NEAR(2 * through.r, 0.0045, 5e-5);
    const Circle bore = fit_hole(mounted, h[0], h[1], kMountZ + 0.006);  // in the counterbore
    EXPECT_NEAR(bore.x, h[0], 5e-5);
    EXPECT_NEAR(bore.y, h[1], 5e-5);
    EXPECT_NEAR(2 * bore.r, 0.008, 5e-5);
    // through: nothing above the mount face along the axis (the head's channel is clear)
    EXPECT_FALSE(std::isfinite(ray_hit_distance(mounted, Vec3(h[0], h[1], kMountZ - 0.001), Vec3::UnitZ())));
  }
  const double dowels[2][2] = {{-0.024, 0}, {-0.004, 0.012}};
  for (const auto& d : dowels) {
    const Circle pin = fit_hole(mounted, d[0], d[1], kMountZ + 0.003);
    EXPECT_NEAR(pin.x, d[0], 5e-5);
    EXPECT_NEAR(pin.y, d[1], 5e-5);
    EXPECT_NEAR(2 * pin.r, 0.004, 5e-5);
    // blind: a ray up the axis from below meets the hole's floor 6 mm above the mount face
    EXPECT_NEAR(ray_hit_distance(mounted, Vec3(d[0], d[1], kMountZ - 0.001), Vec3::UnitZ()), 0.007, 1e-6);
  }
  // the mount face is still the back end, and the flange reaches x = −28 and y = ±16 mm
  const Aabb b = bounding_box(mounted);
  EXPECT_NEAR(b.min.z(), kMountZ, 1e-9);
  EXPECT_NEAR(b.min.x(), -0.028, 1e-9);
  EXPECT_NEAR(b.min.y(), -0.016, 1e-9);
  EXPECT_NEAR(b.max.y(), 0.016, 1e-9);
}

TEST(FingerMount, WallAroundEachHoleIsMeasuredOnTheMesh) {
  const GripperPreset p = custom_preset();
  const TriMesh mounted = mount_finger(block_finger(), kMountZ, *p.mount);
  const MountCheck c = check_mount(mounted, kMountZ, *p.mount);
  ASSERT_EQ(c.walls.size(), 6u);  // 2 holes, 2 counterbores, 2 dowels
  // Hole 1 at (−18, −8), r 2.25: to the flange's side y = −16 it is 16 − 8 − 2.25 = 5.75 mm, to the
  // dowel at (−24, 0), r 2 (below its 6 mm depth): 10 − 2.25 − 2 = 5.75 mm.
  EXPECT_EQ(c.walls[0].what, "hole 1");
  EXPECT_NEAR(c.walls[0].min_wall_m, 0.00575, 1e-4);
  // Its counterbore, r 4: 16 − 8 − 4 = 4 mm to the side.
  EXPECT_EQ(c.walls[1].what, "hole 1 counterbore");
  EXPECT_NEAR(c.walls[1].min_wall_m, 0.004, 1e-4);
  // Dowel 2 at (−4, 12), r 2: 16 − 12 − 2 = 2 mm to the side, the thinnest wall of all.
  EXPECT_EQ(c.walls[5].what, "dowel 2");
  EXPECT_NEAR(c.walls[5].min_wall_m, 0.002, 1e-4);
  EXPECT_NEAR(c.min_wall_m, 0.002, 1e-4);
  EXPECT_NE(c.problems(0.0025).find("dowel 2"), std::string::npos);
  EXPECT_EQ(c.problems(0.0015), "");
}

TEST(FingerMount, AScrewChannelThroughTheFingerIsRefused) {
  MountInterface m;
  m.flange_x_min_m = -0.02, m.flange_x_max_m = 0, m.flange_y_min_m = -0.01, m.flange_y_max_m = 0.01;
  m.flange_thickness_m = 0.006;
  m.holes.push_back({-0.005, 0, 0.0045, 0.008, 0.003, "under the finger"});
  try {
    mount_finger(block_finger(), kMountZ, m);
    FAIL() << "a hole under the finger's body was cut";
  } catch (const InvalidDesign& e) {
    EXPECT_NE(std::string(e.what()).find("runs through the finger's body"), std::string::npos) << e.what();
  }
}

TEST(FingerMount, PresetErrorsNameTheFileAndField) {
  test::TempDir dir;
  const std::string base = "name: x\nsources: {a: doc}\nstroke_mm: {value: 50, source: a}\nforce_n: {min: 1, max: 10, source: a}\n"
                           "fingers: {base: {shape: block, size_mm: [10, 20, 50]}, source: fingerforge}\n";
  test::write_text(dir / "nosource.yaml", base + "mount: {source: b, flange: {x_mm: [-20, 0], y_mm: [-10, 10], thickness_mm: 5}}\n");
  test::write_text(dir / "outside.yaml", base + "mount: {source: a, flange: {x_mm: [-20, 0], y_mm: [-10, 10], thickness_mm: 5},"
                                                " holes: [{xy_mm: [-19, 0], diameter_mm: 4}]}\n");
  test::write_text(dir / "silent.yaml", base);
  auto message = [](const std::filesystem::path& f) {
    try {
      load_gripper_preset(f);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message(dir / "nosource.yaml").find("mount.source"), std::string::npos) << message(dir / "nosource.yaml");
  EXPECT_NE(message(dir / "nosource.yaml").find("nosource.yaml:"), std::string::npos);
  EXPECT_NE(message(dir / "outside.yaml").find("does not lie inside the flange"), std::string::npos) << message(dir / "outside.yaml");
  EXPECT_NE(message(dir / "silent.yaml").find("not_given"), std::string::npos) << message(dir / "silent.yaml");
}

TEST(GripperPresets, EveryShippedPresetLoadsAndNamesItsSources) {
  const auto all = list_gripper_presets();
  for (const char* name : {"robotiq-2f-85", "robotiq-hand-e", "onrobot-rg2", "franka-hand", "custom"}) {
    ASSERT_TRUE(all.count(name)) << name;
    const GripperPreset p = load_gripper_preset(all.at(name));
    EXPECT_EQ(p.name, name);
    EXPECT_GT(p.stroke_m, 0);
    for (const char* field : {"stroke_mm", "force_n", "fingers"}) EXPECT_TRUE(p.source_of.count(field)) << name << " " << field;
    EXPECT_TRUE(p.mount || !p.not_given.empty()) << name;
  }
}

}  // namespace
}  // namespace ff
