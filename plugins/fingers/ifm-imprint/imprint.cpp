#include "imprint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>


namespace ff::ifm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A map over the margin-extended node grid.
struct Grid {
  int ny = 0, nz = 0;
  std::vector<double> v;
  Grid(int ny_, int nz_, double fill) : ny(ny_), nz(nz_), v(static_cast<std::size_t>(ny_) * nz_, fill) {}
  double& at(int j, int k) { return v[static_cast<std::size_t>(k) * ny + j]; }
  double at(int j, int k) const { return v[static_cast<std::size_t>(k) * ny + j]; }
};

// out(p) = min over nodes q within radius of in(q) + profile(|p − q|): grey-scale erosion of
// the free space in front of the finger with a radially symmetric structuring element.
template <class Profile>
Grid erode(const Grid& in, double dy, double dz, double radius, Profile profile) {
  if (radius <= 0) return in;
  const int ry = static_cast<int>(std::floor(radius / dy + 1e-9)), rz = static_cast<int>(std::floor(radius / dz + 1e-9));
  struct Tap {
    int dj, dk;
    double add;
  };
  std::vector<Tap> taps;
  for (int dk = -rz; dk <= rz; ++dk)
    for (int dj = -ry; dj <= ry; ++dj) {
      const double d = std::hypot(dj * dy, dk * dz);
      if (d <= radius + 1e-12) taps.push_back({dj, dk, profile(d)});
    }
  Grid out(in.ny, in.nz, kInf);
  for (int k = 0; k < in.nz; ++k)
    for (int j = 0; j < in.ny; ++j) {
      double best = kInf;
      for (const Tap& t : taps) {
        const int jj = j + t.dj, kk = k + t.dk;
        if (jj < 0 || kk < 0 || jj >= in.ny || kk >= in.nz) continue;
        best = std::min(best, in.at(jj, kk) + t.add);
      }
      out.at(j, k) = best;
    }
  return out;
}

}  // namespace

ObjectColumns object_columns(const FingerHost& host, const TriMesh& object_F, const HeightFieldSolid& base, int margin) {
  ObjectColumns c;
  c.image = columns_along_x(host, object_F, base, margin);
  c.margin = margin;
  return c;
}

double first_contact(const ObjectColumns& cols, const HeightFieldSolid& base) {
  double u = kInf;
  for (int k = 0; k < base.nz; ++k)
    for (int j = 0; j < base.ny; ++j) {
      if (base.empty(base.index(j, k))) continue;
      const double front = base.front[base.index(j, k)];
      for (const auto& [a, b] : cols.at(j, k))
        if (a >= front) u = std::min(u, a - front);  // an interval ahead of the face
    }
  return u;
}

HeightFieldSolid imprint(const HeightFieldSolid& base, const ObjectColumns& cols, double shift_m, double travel_m,
                         const ImprintParams& p, const std::string& finger_name) {
  const int M = cols.margin;
  const int NY = base.ny + 2 * M, NZ = base.nz + 2 * M;
  auto clamp_node = [&](int J, int K) {
    return base.index(std::clamp(J - M, 0, base.ny - 1), std::clamp(K - M, 0, base.nz - 1));
  };
  // A: the lowest x the swept object reaches from the front; B: the highest it reaches from behind.
  Grid A(NY, NZ, kInf), B(NY, NZ, -kInf);
  for (int K = 0; K < NZ; ++K)
    for (int J = 0; J < NY; ++J) {
      const int n = clamp_node(J, K);
      const double front = base.front[n], back = base.back[n];
      for (const auto& [a, b] : cols.image.at(J, K)) {
        // In the frame of the finger at the imprint pose the column's interval is
        // [a + shift − travel, b + shift − travel]; swept back over the travel it spans:
        const double lo = a + shift_m - travel_m, hi = b + shift_m;
        if (hi >= front) A.at(J, K) = std::min(A.at(J, K), lo);  // reaches the face: cut from the front
        else if (lo <= back) B.at(J, K) = std::max(B.at(J, K), hi);  // only behind: cut from the back
        else A.at(J, K) = std::min(A.at(J, K), lo);  // inside only: cut through to the face (conservative)
      }
    }
  // Clearance: the object grown by a hemisphere; funnel: then by a cone out to the funnel width.
  const double c = p.clearance_m;
  Grid Ac = erode(A, base.dy, base.dz, c, [c](double d) { return -std::sqrt(std::max(0.0, c * c - d * d)); });
  Grid negB(NY, NZ, kInf);
  for (std::size_t i = 0; i < B.v.size(); ++i) negB.v[i] = -B.v[i];
  Grid Bc = erode(negB, base.dy, base.dz, c, [c](double d) { return -std::sqrt(std::max(0.0, c * c - d * d)); });
  const double slope = std::tan(std::clamp(p.funnel_angle_rad, 1e-3, 1.5707));
  Grid Af = p.funnel_angle_rad >= 1.5707 ? Ac : erode(Ac, base.dy, base.dz, p.funnel_width_m, [slope](double d) { return d * slope; });

  HeightFieldSolid out = base;
  std::vector<double> depth(base.front.size(), 0.0);
  for (int k = 0; k < base.nz; ++k)
    for (int j = 0; j < base.ny; ++j) {
      const int n = base.index(j, k);
      // An empty node (no material, the field of a drawn body) is cut as its nearest node with
      // material would be, so that the cut reaches past the body's outline between nodes.
      if (p.front_cut) depth[n] = std::max(0.0, base.front[n] - Af.at(j + M, k + M));
      out.back[n] = std::max(base.back[n], -Bc.at(j + M, k + M));
    }
  // Smoothing of the cut depth: a box mean, kept only where it cuts deeper (never shallower).
  if (p.smoothing_m > 0) {
    const int ry = static_cast<int>(std::floor(p.smoothing_m / base.dy)), rz = static_cast<int>(std::floor(p.smoothing_m / base.dz));
    std::vector<double> smooth(depth.size(), 0.0);
    for (int k = 0; k < base.nz; ++k)
      for (int j = 0; j < base.ny; ++j) {
        double sum = 0;
        int cnt = 0;
        for (int dk = -rz; dk <= rz; ++dk)
          for (int dj = -ry; dj <= ry; ++dj) {
            const int jj = std::clamp(j + dj, 0, base.ny - 1), kk = std::clamp(k + dk, 0, base.nz - 1);
            sum += depth[base.index(jj, kk)];
            ++cnt;
          }
        smooth[base.index(j, k)] = sum / cnt;
      }
    for (std::size_t i = 0; i < depth.size(); ++i) depth[i] = std::max(depth[i], smooth[i]);
  }
  for (int k = 0; k < base.nz; ++k)
    for (int j = 0; j < base.ny; ++j) {
      const int n = base.index(j, k);
      out.front[n] = base.front[n] - depth[n];
      if (base.empty(n)) continue;  // no material: no wall to keep
      const double t0 = base.front[n] - base.back[n];
      if (base.on_rim(j, k) && t0 == 0) {  // a round finger's rim line: no material to cut
        out.front[n] = out.back[n] = base.back[n];
        continue;
      }
      if (t0 >= p.min_wall_m) {
        if (out.front[n] - out.back[n] < p.min_wall_m) {
          std::ostringstream o;
          o << "the imprint leaves " << std::max(0.0, out.front[n] - out.back[n]) * 1e3 << " mm of the " << finger_name
            << " finger at y = " << base.y(j) * 1e3 << " mm, z = " << base.z(k) * 1e3 << " mm; the printable minimum is "
            << p.min_wall_m * 1e3 << " mm (reduce depth or clearance, or use a thicker base finger)";
          throw InvalidDesign(o.str());
        }
      } else {
        // Near a round finger's rim the base itself is thinner than the minimum: keep a sliver
        // (at most 10 µm of overlap with the object there) so the solid stays manifold.
        out.front[n] = std::max(out.front[n], out.back[n] + std::min(1e-5, t0 / 2));
      }
    }
  return out;
}

IfmSpec section(const Scenario& s) {
  IfmSpec ifm;
  std::string written_as = "ifm";
  const SectionNode* node = find_section(s, {"ifm", "ifm-imprint"}, &written_as);
  if (!node) return ifm;  // defaults: the section is optional
  SectionFields f(*node, "fingers." + written_as, s.file);
  ifm.cell_m = f.number_in("cell_mm", 0.05, 5, 0.5) * 1e-3;
  if (f.has("parameters")) ifm.params = read_parameters(f.map("parameters"));
  else f.node("parameters", false);
  f.finish();
  return ifm;
}

std::vector<ParamSpec> imprint_parameters(const Scenario& s, const std::vector<ParamSpec>& more) {
  std::vector<ParamSpec> d{
      {"depth", "mm", 1.0, 0.0, 5.0, false},             // closing past first contact
      {"clearance", "mm", 0.2, 0.0, 2.0, false},         // object grown by this before cutting
      {"funnel_angle", "deg", 45.0, 10.0, 90.0, false},  // funnel wall from the face plane; 90: none
      {"funnel_width", "mm", 1.0, 0.0, 5.0, false},      // how far the funnel reaches around the imprint
      {"smoothing", "mm", 0.0, 0.0, 3.0, false},         // box-filter radius on the cut depth
      {"cut_left", "", 1.0, 0.0, 1.0, true},             // 1: the left finger gets a cut-out
      {"cut_right", "", 1.0, 0.0, 1.0, true},
  };
  d.insert(d.end(), more.begin(), more.end());
  return apply_overrides(d, section(s).params, s.file.string() + ": fingers.ifm.parameters");
}

ImprintedPair imprint_pair(const FingerHost& host, const Scenario& s, const TriMesh& object, const HeightFieldSolid& base_left,
                           const HeightFieldSolid& base_right, const ParamValues& v) {
  ImprintParams p;
  p.depth_m = v.at("depth") * 1e-3;
  p.clearance_m = v.at("clearance") * 1e-3;
  p.funnel_angle_rad = v.at("funnel_angle") * std::numbers::pi / 180;
  p.funnel_width_m = v.at("funnel_width") * 1e-3;
  p.smoothing_m = v.at("smoothing") * 1e-3;
  p.min_wall_m = s.fingers.min_wall_m;
  struct Finger {
    Side side;
    const HeightFieldSolid* base;
    ObjectColumns cols;
    double contact = 0;
  };
  Finger fingers[2] = {{Side::Left, &base_left, {}, 0}, {Side::Right, &base_right, {}, 0}};
  const Pose X_TO = s.X_OT_nominal.inverse();
  for (Finger& f : fingers) {
    const int margin = static_cast<int>(std::ceil((p.clearance_m + p.funnel_width_m) / std::min(f.base->dy, f.base->dz))) + 1;
    TriMesh obj = object;
    transform(obj, X_TF_open(s, f.side).inverse() * X_TO);
    f.cols = object_columns(host, obj, *f.base, margin);
    f.contact = first_contact(f.cols, *f.base);
    if (!std::isfinite(f.contact))
      throw InvalidDesign(std::string("at the imprint pose (the nominal grasp) the ") + to_string(f.side) +
                          " finger closes on nothing: no part of the object lies ahead of its face");
  }
  // Coupled fingers close together: centre the object between them so both touch at the same
  // travel, then close `depth` further.
  const double centre = 0.5 * (fingers[0].contact + fingers[1].contact);
  const double travel = centre + p.depth_m;
  if (travel > s.gripper.stroke_m / 2 + 1e-9)
    throw InvalidDesign("the imprint pose needs " + std::to_string(travel * 2e3) + " mm of stroke; the gripper has " +
                        std::to_string(s.gripper.stroke_m * 1e3) + " mm");
  ImprintedPair out;
  out.closed_travel_m = travel;
  out.closed_shift_x_T_m = centre - fingers[0].contact;  // the left finger's +x_F is +x_T
  for (Finger& f : fingers) {
    ImprintParams pf = p;
    pf.front_cut = v.at(f.side == Side::Left ? "cut_left" : "cut_right") >= 0.5;
    (f.side == Side::Left ? out.left : out.right) =
        imprint(*f.base, f.cols, centre - f.contact, travel, pf, to_string(f.side));
  }
  return out;
}

}  // namespace ff::ifm
