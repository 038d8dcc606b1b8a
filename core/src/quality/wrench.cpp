// W: the Ferrari–Canny ε of the contacts at hold, with Qhull's reentrant C API.
#include <cmath>
#include <cstdio>
#include <memory>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "fingerforge/quality.hpp"

namespace ff {

std::vector<WrenchContact> wrench_contacts(const GraspRecord& r, const Vec3& p_Ocm) {
  std::vector<WrenchContact> out;
  const Pose X_OW = r.X_WO_final.inverse();
  for (const Contact& c : r.contacts_at_hold) {
    if (c.body_a != kObjectBody && c.body_b != kObjectBody) continue;
    // n_W points from b into a: into the object when the object is a.
    const Vec3 n_W = c.body_a == kObjectBody ? c.n_W : Vec3(-c.n_W);
    out.push_back({X_OW * c.p_W - p_Ocm, X_OW.linear() * n_W});
  }
  return out;
}

double ferrari_canny(const std::vector<WrenchContact>& contacts, double mu, double torque_radius_m, int edges) {
  if (contacts.empty() || torque_radius_m <= 0) return 0.0;
  // The primitive wrenches: per contact, the edges of the linearized friction cone of a unit
  // normal force, with torques about the centre of mass scaled by 1/r.
  std::vector<coordT> points;
  points.reserve(contacts.size() * edges * 6);
  for (const WrenchContact& c : contacts) {
    const Vec3 n = c.n.normalized();
    const Vec3 t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    for (int k = 0; k < edges; ++k) {
      const double a = 2 * 3.14159265358979323846 * k / edges;
      const Vec3 f = n + mu * (std::cos(a) * t1 + std::sin(a) * t2);
      const Vec3 tau = c.p_m.cross(f) / torque_radius_m;
      for (int i = 0; i < 3; ++i) points.push_back(f[i]);
      for (int i = 0; i < 3; ++i) points.push_back(tau[i]);
    }
  }
  const int count = static_cast<int>(points.size() / 6);
  if (count < 7) return 0.0;  // fewer than a 6-simplex: no hull around the origin
  qhT qh_qh;
  qhT* qh = &qh_qh;
  std::unique_ptr<FILE, int (*)(FILE*)> devnull(std::fopen("/dev/null", "w"), &std::fclose);
  qh_zero(qh, devnull.get());
  char options[] = "qhull";
  const int exitcode = qh_new_qhull(qh, 6, count, points.data(), False, options, nullptr, devnull.get());
  double eps = 0.0;
  if (exitcode == 0) {
    // Facet planes: normal·x + offset = 0 with inner points below; the origin is inside when
    // every offset is negative, and ε is the distance to the nearest facet.
    eps = std::numeric_limits<double>::infinity();
    facetT* facet;
    FORALLfacets {
      const double d = -facet->offset;
      if (d <= 0) {
        eps = 0.0;
        break;
      }
      eps = std::min(eps, d);
    }
    if (!std::isfinite(eps)) eps = 0.0;
  }
  // A degenerate (flat) wrench set makes Qhull fail: such a grasp has no 6-D force closure.
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  return eps;
}

}  // namespace ff
