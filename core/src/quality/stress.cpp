// T: the finger as an Euler–Bernoulli cantilever. Sections are sliced from the mesh; their
// area moments come from Green's theorem over the cut segments, each oriented by its
// triangle's outward normal, so the loops never need to be assembled.
#include <cmath>

#include "fingerforge/quality.hpp"

namespace ff {

Section section_at(const TriMesh& m, double z) {
  double A2 = 0, Sx6 = 0, Ixx12 = 0;  // 2A, 6·∫x dA, 12·∫x² dA (about the origin)
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
  for (const auto& t : m.triangles) {
    const Vec3* v[3] = {&m.vertices[t[0]], &m.vertices[t[1]], &m.vertices[t[2]]};
    Vec3 pts[2];
    int n = 0;
    for (int k = 0; k < 3 && n < 2; ++k) {
      const Vec3& a = *v[k];
      const Vec3& b = *v[(k + 1) % 3];
      if ((a.z() < z) == (b.z() < z)) continue;
      const double s = (z - a.z()) / (b.z() - a.z());
      pts[n++] = a + s * (b - a);
    }
    if (n < 2) continue;
    const Vec3 normal = (*v[1] - *v[0]).cross(*v[2] - *v[0]);
    const Vec3 dir = Vec3::UnitZ().cross(normal);  // boundary direction, counter-clockwise seen from +z
    if ((pts[1] - pts[0]).dot(dir) < 0) std::swap(pts[0], pts[1]);
    const double x1 = pts[0].x(), y1 = pts[0].y(), x2 = pts[1].x(), y2 = pts[1].y();
    const double cross = x1 * y2 - x2 * y1;
    A2 += cross;
    Sx6 += (x1 + x2) * cross;
    Ixx12 += (x1 * x1 + x1 * x2 + x2 * x2) * cross;
    xmin = std::min({xmin, x1, x2});
    xmax = std::max({xmax, x1, x2});
  }
  Section s;
  s.area_m2 = A2 / 2;
  if (s.area_m2 <= 0) return Section{};
  s.centroid_x_m = Sx6 / 6 / s.area_m2;
  s.I_m4 = Ixx12 / 12 - s.area_m2 * s.centroid_x_m * s.centroid_x_m;
  s.c_m = std::max(xmax - s.centroid_x_m, s.centroid_x_m - xmin);
  return s;
}

Stress finger_stress(const TriMesh& finger, double force_N, double contact_z_m, double station_m) {
  Stress out;
  const Aabb b = bounding_box(finger);
  const double mount = b.min.z();
  // Stations every station_m from the mount to the contact, nudged off the mesh's vertex rows.
  for (double z = mount + 1e-7; z < contact_z_m; z += station_m) {
    const Section s = section_at(finger, z);
    if (s.I_m4 <= 0) continue;
    const double sigma = force_N * (contact_z_m - z) * s.c_m / s.I_m4;
    if (sigma > out.max_Pa) {
      out.max_Pa = sigma;
      out.at_z_m = z;
    }
  }
  return out;
}

}  // namespace ff
