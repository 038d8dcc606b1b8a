// The mounting interface added to a finger: CGAL's corefinement does the booleans on exact
// (EPECK) coordinates, because the flange's back face is coplanar with the finger's mount face by
// construction, and coplanar faces are where floating-point booleans fail (cgal_mesh.hpp).
#include "fingerforge/finger_mount.hpp"

#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/intersection.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "cgal_mesh.hpp"
#include "fingerforge/sdk/fingers.hpp"

namespace ff {

namespace {

using cgal::from_cgal;
using cgal::Mesh;
using cgal::to_cgal;
namespace PMP = CGAL::Polygon_mesh_processing;

// Segments of every hole's polygon. Its vertices sit on r / cos(π/n), so the hole is at least
// its nominal radius everywhere (a screw always fits); at 64 segments the corners stand out by
// 0.12 % of r (3 µm on an M4 clearance hole).
constexpr int kHoleSegments = 64;

// A prism along z with a regular polygon section, from z0 to z1 (z1 > z0).
Mesh hole_prism(double x, double y, double r, double z0, double z1) {
  const double rv = r / std::cos(std::numbers::pi / kHoleSegments);
  return to_cgal(make_cylinder_mesh(rv, z1 - z0, kHoleSegments, Pose(Eigen::Translation3d(x, y, 0.5 * (z0 + z1)))));
}

Mesh box(double x0, double x1, double y0, double y1, double z0, double z1) {
  const Vec3 c(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (z0 + z1));
  return to_cgal(make_box_mesh(Vec3(0.5 * (x1 - x0), 0.5 * (y1 - y0), 0.5 * (z1 - z0)), Pose(Eigen::Translation3d(c))));
}

std::string mm(double m) {
  std::ostringstream o;
  o.precision(4);
  o << m * 1000 << " mm";
  return o.str();
}

void subtract(Mesh& solid, Mesh cutter, const std::string& what) {
  if (!PMP::corefine_and_compute_difference(solid, cutter, solid))
    throw InvalidDesign("mount: cutting " + what + " failed (the boolean would not give a 2-manifold solid)");
}

}  // namespace

TriMesh mount_finger(const TriMesh& finger_F, double mount_z_m, const MountInterface& mount) {
  if (mount.empty()) return finger_F;
  const Aabb b = bounding_box(finger_F);
  const double z_front = mount_z_m + mount.flange_thickness_m;  // the flange's face towards the tip
  const double z_top = b.max.z() + 0.001;                       // past the finger's far end
  const double z_below = mount_z_m - 0.001;                     // past the mount face
  Mesh solid = to_cgal(finger_F);
  if (!CGAL::is_closed(solid)) throw InvalidDesign("mount: the finger is not a closed solid");
  const Mesh body = solid;  // the finger as generated, for the access-channel check
  if (mount.flange_thickness_m > 0) {
    if (!(mount.flange_x_max_m > mount.flange_x_min_m && mount.flange_y_max_m > mount.flange_y_min_m))
      throw InvalidDesign("mount: the flange's x and y ranges are empty");
    Mesh flange = box(mount.flange_x_min_m, mount.flange_x_max_m, mount.flange_y_min_m, mount.flange_y_max_m, mount_z_m,
                      z_front);
    if (!PMP::corefine_and_compute_union(solid, flange, solid))
      throw InvalidDesign("mount: joining the flange to the finger failed");
  }
  for (std::size_t i = 0; i < mount.holes.size(); ++i) {
    const MountHole& h = mount.holes[i];
    const std::string what = "hole " + std::to_string(i + 1) + " at x " + mm(h.x_m) + ", y " + mm(h.y_m);
    const double r_head = std::max(h.diameter_m, h.counterbore_diameter_m) / 2;
    // Above the flange the screw head and the driver need a clear channel. It must run beside
    // the finger, not through it: a channel through the finger's body would cut its contact
    // faces, which the design never saw.
    const double z_head = h.counterbore_diameter_m > 0 ? z_front - h.counterbore_depth_m : z_front;
    if (z_top > z_front + 1e-6) {
      Mesh channel = hole_prism(h.x_m, h.y_m, r_head, z_front + 0.0002, z_top);
      if (PMP::do_intersect(channel, body))
        throw InvalidDesign("mount: " + what + ": the screw head's access channel (" + mm(2 * r_head) +
                            " wide) runs through the finger's body; the pattern needs the hole beside the finger");
    }
    subtract(solid, hole_prism(h.x_m, h.y_m, h.diameter_m / 2, z_below, z_top), what);
    if (h.counterbore_diameter_m > 0) subtract(solid, hole_prism(h.x_m, h.y_m, r_head, z_head, z_top), what + " (counterbore)");
  }
  for (std::size_t i = 0; i < mount.dowels.size(); ++i) {
    const DowelHole& d = mount.dowels[i];
    subtract(solid, hole_prism(d.x_m, d.y_m, d.diameter_m / 2, z_below, mount_z_m + d.depth_m),
             "dowel hole " + std::to_string(i + 1) + " at x " + mm(d.x_m) + ", y " + mm(d.y_m));
  }
  TriMesh out = from_cgal(solid);
  weld(out);
  return out;
}

double ray_hit_distance(const TriMesh& mesh, const Vec3& p, const Vec3& d) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    if (const auto t = line_triangle(mesh, i, p, d); t && *t > 1e-9 && *t < best) best = *t;
  return best;
}

MountCheck check_mount(const TriMesh& mounted_F, double mount_z_m, const MountInterface& mount) {
  MountCheck c;
  c.min_wall_m = std::numeric_limits<double>::infinity();
  auto measure = [&](const std::string& what, double x, double y, double r, double z0, double z1) {
    HoleWall w{what, std::numeric_limits<double>::infinity()};
    for (double f : {0.2, 0.5, 0.8}) {
      const double z = z0 + f * (z1 - z0);
      for (int k = 0; k < 72; ++k) {
        const double a = 2 * std::numbers::pi * k / 72 + 0.013;  // off the polygon's vertices
        const Vec3 dir(std::cos(a), std::sin(a), 0);
        // start just inside the material, past the hole's wall (polygon corners stand out 0.12 %)
        const Vec3 start = Vec3(x, y, z) + (r * 1.002 + 1e-6) * dir;
        w.min_wall_m = std::min(w.min_wall_m, ray_hit_distance(mounted_F, start, dir));
      }
    }
    c.min_wall_m = std::min(c.min_wall_m, w.min_wall_m);
    c.walls.push_back(w);
  };
  const double z_front = mount_z_m + mount.flange_thickness_m;
  for (std::size_t i = 0; i < mount.holes.size(); ++i) {
    const MountHole& h = mount.holes[i];
    const double z_cb = h.counterbore_diameter_m > 0 ? z_front - h.counterbore_depth_m : z_front;
    measure("hole " + std::to_string(i + 1), h.x_m, h.y_m, h.diameter_m / 2, mount_z_m, z_cb);
    if (h.counterbore_diameter_m > 0)
      measure("hole " + std::to_string(i + 1) + " counterbore", h.x_m, h.y_m, h.counterbore_diameter_m / 2, z_cb, z_front);
  }
  for (std::size_t i = 0; i < mount.dowels.size(); ++i) {
    const DowelHole& d = mount.dowels[i];
    measure("dowel " + std::to_string(i + 1), d.x_m, d.y_m, d.diameter_m / 2, mount_z_m, mount_z_m + d.depth_m);
  }
  return c;
}

std::string MountCheck::problems(double required_m) const {
  std::string out;
  for (const HoleWall& w : walls)
    if (w.min_wall_m < required_m)
      out += "mount: the wall around " + w.what + " is " + mm(w.min_wall_m) + ", thinner than " + mm(required_m) + "\n";
  return out;
}

}  // namespace ff
