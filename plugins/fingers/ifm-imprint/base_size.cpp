#include "base_size.hpp"

#include <string>

namespace ff::ifm {
namespace {

const FingerShape& shape_of(const Scenario& s, Side side) { return side == Side::Left ? s.fingers.left : s.fingers.right; }
std::string key(const char* what, Side side) { return std::string(what) + "_" + to_string(side); }

}  // namespace

std::vector<ParamSpec> base_size_parameters(const Scenario& s) {
  std::vector<ParamSpec> d;
  for (Side side : {Side::Left, Side::Right}) {
    const FingerShape& f = shape_of(s, side);
    if (f.kind != FingerShape::Kind::Block) continue;
    const double w_mm = f.width_m * 1e3;
    d.push_back({key("width", side), "mm", w_mm, w_mm, w_mm, true});
  }
  d.push_back({"standoff", "mm", 0.0, 0.0, 0.0, true});
  return d;
}

HeightFieldSolid sized_base_field(const Scenario& s, Side side, const ParamValues& values, double cell_m) {
  const SizedBase b = sized_base(s, side, values);
  HeightFieldSolid h = base_height_field(b.shape, cell_m);
  for (double& x : h.front) x += b.standoff_m;
  if (b.shape.kind == FingerShape::Kind::Round)
    for (double& x : h.back) x += b.standoff_m;
  return h;
}

SizedBase sized_base(const Scenario& s, Side side, const ParamValues& values) {
  SizedBase b;
  b.shape = shape_of(s, side);
  if (const auto it = values.find("standoff"); it != values.end()) b.standoff_m = it->second * 1e-3;
  if (b.shape.kind != FingerShape::Kind::Block) return b;
  if (const auto it = values.find(key("width", side)); it != values.end()) b.shape.width_m = it->second * 1e-3;
  return b;
}

}  // namespace ff::ifm
