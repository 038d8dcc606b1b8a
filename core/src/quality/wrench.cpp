// W: the Ferrari–Canny ε of the contacts at hold, with Qhull's reentrant C API.
//
// ε is the distance from the origin to the nearest facet of the hull of the primitive wrenches.
// The hull itself is not needed, only that facet, and the whole 6-D hull is expensive and
// fragile: ~10 contacts × 8 cone edges give 80 points, 3 000–7 000 facets and ~19 ms per grasp,
// and on nearly degenerate sets (flat finger faces: many contacts share a normal) Qhull's
// merging ends in a "wide merge" error, which scored such grasps 0 although they hold.
// So the hull is grown from the inside out, only where the nearest facet is (as GJK's
// expanding-polytope step does for penetration depth):
//   1. start from a few extreme points that span the 6 dimensions;
//   2. take the hull's facet nearest the origin, at signed distance d along its normal u;
//   3. if no wrench lies beyond that facet's plane (u·w ≤ d for all w), the plane supports the
//      whole set: ε = max(d, 0), since the hull so far lies inside the full one (ε ≥ d) and
//      the full one lies on the near side of the plane (ε ≤ d);
//   4. else add the wrench farthest along u to the hull (Qhull's incremental step) and go to 2.
// Every round adds a point, so it ends; on the bracket's holds it takes ~8 rounds and ~18
// points, and agrees with the full hull to 1e-14 where the full hull succeeds.
#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>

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

namespace {

constexpr int kDim = 6;
using Wrench = Eigen::Matrix<double, kDim, 1>;
// A vector of wrenches is Qhull's point array as it is: kDim coordinates per point, contiguous.
static_assert(sizeof(Wrench) == kDim * sizeof(double));

// A wrench set whose points lie within this distance of a 5-D affine subspace is flat: its ε
// is below this, i.e. nothing (held grasps score 1e-3 to 1e-1), and Qhull cannot start on it.
constexpr double kFlat = 1e-7;
// A wrench counts as beyond a facet when it is farther out than rounding (coordinates are O(1)).
constexpr double kBeyond = 1e-12;

// Per contact, the edges of the linearized friction cone of a unit normal force, with torques
// about the centre of mass scaled by 1/r.
std::vector<Wrench> primitive_wrenches(const std::vector<WrenchContact>& contacts, double mu, double r, int edges) {
  std::vector<Wrench> w;
  w.reserve(contacts.size() * static_cast<std::size_t>(edges));
  for (const WrenchContact& c : contacts) {
    const Vec3 n = c.n.normalized();
    const Vec3 t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    for (int k = 0; k < edges; ++k) {
      const double a = 2 * 3.14159265358979323846 * k / edges;
      const Vec3 f = n + mu * (std::cos(a) * t1 + std::sin(a) * t2);
      Wrench x;
      x << f, c.p_m.cross(f) / r;
      w.push_back(x);
    }
  }
  return w;
}

// The start of the hull: the extreme wrenches along ±each axis, completed greedily (the wrench
// farthest from the span so far) until they span 6 dimensions. Empty when the set is flat.
std::vector<int> start_points(const std::vector<Wrench>& w) {
  std::vector<int> chosen;
  std::vector<Wrench> basis;  // orthonormal directions spanned by chosen[i] − chosen[0]
  auto residual = [&](int i) {
    Wrench d = w[static_cast<std::size_t>(i)] - w[static_cast<std::size_t>(chosen.front())];
    for (const Wrench& b : basis) d -= b.dot(d) * b;
    return d;
  };
  auto take = [&](int i) {
    if (chosen.empty()) {
      chosen.push_back(i);
      return;
    }
    const Wrench d = residual(i);
    if (basis.size() < kDim && d.norm() > kFlat) basis.push_back(d.normalized());
    if (std::find(chosen.begin(), chosen.end(), i) == chosen.end()) chosen.push_back(i);
  };
  const int count = static_cast<int>(w.size());
  for (int axis = 0; axis < kDim; ++axis)
    for (double sign : {1.0, -1.0}) {
      int best = 0;
      for (int i = 1; i < count; ++i)
        if (sign * w[static_cast<std::size_t>(i)][axis] > sign * w[static_cast<std::size_t>(best)][axis]) best = i;
      take(best);
    }
  while (basis.size() < kDim) {
    int best = -1;
    double far = kFlat;
    for (int i = 0; i < count; ++i) {
      const double d = residual(i).norm();
      if (d > far) far = d, best = i;
    }
    if (best < 0) return {};  // flat: no 6-D hull around anything
    take(best);
  }
  return chosen;
}

// One Qhull computation: its state, its messages sent to /dev/null, freed whatever happened.
class QhullRun {
 public:
  QhullRun() : devnull_(std::fopen("/dev/null", "w"), &std::fclose) { qh_zero(&qh_, devnull_.get()); }
  ~QhullRun() {
    qh_freeqhull(&qh_, !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(&qh_, &curlong, &totlong);
  }
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;
  /// The hull of `count` points (Qhull keeps pointers into them); false on a Qhull error.
  bool hull(double* points, int count, const char* options) {
    std::string command = std::string("qhull ") + options;
    return qh_new_qhull(&qh_, kDim, count, points, False, command.data(), nullptr, devnull_.get()) == 0;
  }
  qhT* qh() { return &qh_; }

 private:
  qhT qh_;
  std::unique_ptr<FILE, int (*)(FILE*)> devnull_;
};

// The hull's facet nearest the origin and its signed distance d (negative: the origin is
// beyond it). Facet planes are normal·x + offset = 0 with the hull on the negative side.
facetT* nearest_facet(qhT* qh, double& d) {
  facetT* facet;
  facetT* nearest = nullptr;
  d = std::numeric_limits<double>::infinity();
  FORALLfacets {
    if (-facet->offset < d) d = -facet->offset, nearest = facet;
  }
  return nearest;
}

// Steps 2–4 of the file's comment on a started hull. Plain data only from here on: a Qhull error
// longjmps back into this function. Returns false on such an error.
bool expand_to_nearest_facet(qhT* qh, double* all, int count, char* used, double* eps) {
  qh->NOerrexit = False;
  if (setjmp(qh->errexit)) {
    qh->NOerrexit = True;
    return false;
  }
  for (;;) {
    double d;
    facetT* nearest = nearest_facet(qh, d);
    int farthest = -1;
    double reach = d + kBeyond;
    for (int i = 0; i < count; ++i) {
      if (used[i]) continue;
      double along = 0;
      for (int k = 0; k < kDim; ++k) along += nearest->normal[k] * all[kDim * i + k];
      if (along > reach) reach = along, farthest = i;
    }
    if (farthest < 0) {
      *eps = d > 0 ? d : 0.0;
      qh->NOerrexit = True;
      return true;
    }
    used[farthest] = 1;
    qh_addpoint(qh, &all[kDim * farthest], nearest, False);
  }
}

// ε from the hull of all points at once, joggled ("QJ": inputs moved by ~1e-11 so that no facet
// needs merging). The fallback for sets on which the incremental hull hits a precision error.
double nearest_facet_of_joggled_hull(double* all, int count) {
  QhullRun run;
  if (!run.hull(all, count, "QJ")) return 0.0;
  double d;
  nearest_facet(run.qh(), d);
  return std::isfinite(d) && d > 0 ? d : 0.0;
}

}  // namespace

double ferrari_canny(const std::vector<WrenchContact>& contacts, double mu, double torque_radius_m, int edges) {
  if (contacts.empty() || torque_radius_m <= 0) return 0.0;
  std::vector<Wrench> w = primitive_wrenches(contacts, mu, torque_radius_m, edges);  // Qhull keeps pointers into it
  const int count = static_cast<int>(w.size());
  if (count < kDim + 1) return 0.0;  // fewer than a 6-simplex: no hull around the origin
  const std::vector<int> start = start_points(w);
  if (start.empty()) return 0.0;  // flat: no 6-D force closure

  double* all = w.front().data();
  std::vector<double> first;
  std::vector<char> used(static_cast<std::size_t>(count), 0);
  for (int i : start) {
    used[static_cast<std::size_t>(i)] = 1;
    first.insert(first.end(), w[static_cast<std::size_t>(i)].data(), w[static_cast<std::size_t>(i)].data() + kDim);
  }

  double eps = 0.0;
  bool done = false;
  {
    QhullRun run;
    done = run.hull(first.data(), static_cast<int>(start.size()), "") &&
           expand_to_nearest_facet(run.qh(), all, count, used.data(), &eps);
  }
  if (!done) eps = nearest_facet_of_joggled_hull(all, count);
  return eps;
}

}  // namespace ff
