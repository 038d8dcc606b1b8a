// example-groove: block fingers with a V-groove along the finger (z_F), the shape that centres a
// round part across the jaw (y_F). Written against the plugin SDK alone, as a third party would.
//
// Cross-section of one finger in its frame (x_F closing, y_F across; the finger runs from
// z_F = 0 at the tip to z_F = −length):
//
//        y_F
//         ^   back (x = −thickness)      front (x = 0)
//         |   +--------------------------+  y = +width/2
//         |   |                       ,-'   y = +a       a = depth · tan(angle)
//         |   +                    <        x = −depth at the groove's bottom
//         |   |                       `-,   y = −a
//         |   +--------------------------+  y = −width/2
//
// `angle` is the angle between a flank and the closing axis: a part pushed along x_F slides
// down a flank towards y = 0 when tan(angle) exceeds the friction coefficient.
#include <cmath>
#include <string>
#include <vector>

#include "fingerforge/sdk/fingers.hpp"

namespace {

// The closed prism of a polygon (counter-clockwise seen from +z) extruded from z0 to z1 > z0,
// each cap a fan around polygon vertex 0 (the polygon is star-shaped about it).
ff::TriMesh prism(const std::vector<ff::Vec3>& polygon, double z0, double z1) {
  ff::TriMesh m;
  const int n = static_cast<int>(polygon.size());
  for (const ff::Vec3& p : polygon) m.vertices.emplace_back(p.x(), p.y(), z0);
  for (const ff::Vec3& p : polygon) m.vertices.emplace_back(p.x(), p.y(), z1);
  for (int i = 1; i + 1 < n; ++i) {
    m.triangles.push_back({0, i + 1, i});          // bottom cap, facing −z
    m.triangles.push_back({n, n + i, n + i + 1});  // top cap, facing +z
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.push_back({i, j, n + j});  // side wall, facing out
    m.triangles.push_back({i, n + j, n + i});
  }
  return m;
}

class GrooveFingers final : public ff::FingerGenerator {
 public:
  std::vector<ff::ParamSpec> parameters(const ff::Scenario& s) const override {
    // depth up to half the thinner finger: the groove's bottom keeps half the block behind it
    const double max_depth_mm = 0.5e3 * std::min(s.fingers.left.thickness_m, s.fingers.right.thickness_m);
    return {{"groove_depth", "mm", std::min(2.0, max_depth_mm), 0.5, max_depth_mm, false},
            {"groove_angle", "deg", 45.0, 10.0, 75.0, false}};
  }

  ff::FingerPair generate(const ff::FingerRequest& req) const override {
    const ff::Scenario& s = *req.scenario;
    const double depth = req.values.at("groove_depth") * 1e-3;
    const double a = depth * std::tan(req.values.at("groove_angle") * 3.14159265358979323846 / 180);
    ff::FingerPair pair;
    for (ff::Side side : {ff::Side::Left, ff::Side::Right}) {
      const ff::FingerShape& shape = side == ff::Side::Left ? s.fingers.left : s.fingers.right;
      if (shape.kind != ff::FingerShape::Kind::Block)
        throw ff::InvalidDesign(std::string("example-groove: the ") + ff::to_string(side) +
                                " base finger is round; this generator cuts grooves into block fingers");
      const double t = shape.thickness_m, w = shape.width_m / 2;
      if (a > w - s.fingers.min_wall_m)  // a flat of at least the thinnest wall on either side
        throw ff::InvalidDesign("example-groove: a " + std::to_string(2e3 * a) + " mm wide groove leaves less than " +
                                std::to_string(s.fingers.min_wall_m * 1e3) + " mm of the " + ff::to_string(side) +
                                " finger's face on either side");
      const std::vector<ff::Vec3> section{{-t, 0, 0}, {-t, -w, 0}, {0, -w, 0}, {0, -a, 0},
                                          {-depth, 0, 0}, {0, a, 0}, {0, w, 0}, {-t, w, 0}};
      (side == ff::Side::Left ? pair.left : pair.right) = prism(section, -shape.length_m, 0);
    }
    return pair;
  }
};

const char* const kCaps[] = {"example", nullptr};

}  // namespace

FINGERFORGE_PLUGIN(FF_PLUGIN_FINGERS, "example-groove", "1.0.0",
                   "block fingers with a V-groove along the finger (the SDK's out-of-tree example)", GrooveFingers, kCaps)
