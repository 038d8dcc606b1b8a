// pfo-ifm: the two methods of the paper as one design space (its conclusion's proposal). The
// PFO script draws each finger's body with its parameters — the guiding features a designer
// chooses: a slot, a chamfer, a width — and the object is then imprinted into that body with
// the IFM parameters — the form fit that needs no drawing. The optimizer varies both at once;
// either part is held by `fixed: true` on its parameters in fingers.pfo / fingers.ifm.
//
// How the imprint is cut into a drawn body: the body is sampled as a height field along the
// closing axis (height_field_of_mesh), the imprint is computed on that field exactly as for a
// base shape (imprint_pair: same travel, centring, clearance, funnel, smoothing, wall check),
// and what the imprint removed becomes a solid that the body is intersected with (CGAL,
// exact). Where the imprint cuts nothing the body keeps the script's own surface, so a chamfer
// or a round side stays as drawn; the cut surface itself is the field's, at the IFM cell size.
#include <algorithm>
#include <limits>
#include <set>

#include "../ifm-imprint/imprint.hpp"
#include "../pfo-openscad/pfo_render.hpp"
#include "fingerforge/sdk/fingers.hpp"

namespace {

using ff::ifm::HeightFieldSolid;

// The material the imprint keeps, as a solid that the body is intersected with. Per node: the
// imprinted [back, front] where the imprint moved a face; the body's own face (10 µm out) at a
// node next to one that was cut, so that between the two the cut surface falls to the body's
// face as in an IFM finger's height field; and 1 mm past the body's extent farther from any
// cut, so that the intersection leaves the script's own surface there untouched (a chamfer, a
// round side, a pocket's wall). Nodes just beyond the body's outline are cut as their nearest node with
// material (imprint), so a cut at the edge runs out past it.
HeightFieldSolid kept_region(const HeightFieldSolid& body, const HeightFieldSolid& imprinted) {
  double front_far = -std::numeric_limits<double>::infinity(), back_near = std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < body.front.size(); ++n) {
    front_far = std::max(front_far, body.front[n]);
    back_near = std::min(back_near, body.back[n]);
  }
  front_far += 0.001;
  back_near -= 0.001;
  constexpr double kMoved = 1e-9;  // m: a face the imprint moved by less than this is uncut
  // m: an uncut node's face is kept this far outside the body's, so that the two surfaces cross
  // where the cut begins instead of lying in one plane (coincident faces come out of the exact
  // boolean as slivers once rounded to doubles); 10 µm is a fifth of a fine printer's layer.
  constexpr double kOff = 1e-5;
  const std::size_t n_nodes = body.front.size();
  std::vector<char> cut_front(n_nodes), cut_back(n_nodes);
  for (std::size_t i = 0; i < n_nodes; ++i) {
    cut_front[i] = imprinted.front[i] < body.front[i] - kMoved;
    cut_back[i] = imprinted.back[i] > body.back[i] + kMoved;
  }
  const auto next_to = [&](const std::vector<char>& cut, int j, int k) {
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj) {
        const int jj = j + dj, kk = k + dk;
        if (jj >= 0 && kk >= 0 && jj < body.ny && kk < body.nz && cut[body.index(jj, kk)]) return true;
      }
    return false;
  };
  HeightFieldSolid keep = imprinted;
  keep.material.clear();
  for (int k = 0; k < body.nz; ++k)
    for (int j = 0; j < body.ny; ++j) {
      const int n = body.index(j, k);
      keep.front[n] = cut_front[n] ? imprinted.front[n] : next_to(cut_front, j, k) ? body.front[n] + kOff : front_far;
      keep.back[n] = cut_back[n] ? imprinted.back[n] : next_to(cut_back, j, k) ? body.back[n] - kOff : back_near;
    }
  return keep;
}

class PfoIfm final : public ff::FingerGenerator {
 public:
  std::vector<ff::ParamSpec> parameters(const ff::Scenario& s) const override {
    std::vector<ff::ParamSpec> out = ff::pfo::section(s, "pfo-ifm").params;
    for (const ff::ParamSpec& p : ff::ifm::imprint_parameters(s)) {
      for (const ff::ParamSpec& q : out)
        if (q.name == p.name)
          throw ff::InputError(s.file.string() + ": fingers.pfo.parameters: '" + p.name +
                               "' is also a parameter of the imprint (fingers.ifm); pfo-ifm needs distinct names: rename it "
                               "in the script and the scenario");
      out.push_back(p);
    }
    return out;
  }

  ff::FingerPair generate(const ff::FingerRequest& req) const override {
    const ff::Scenario& s = *req.scenario;
    const ff::pfo::PfoSpec pfo = ff::pfo::section(s, "pfo-ifm");
    std::set<std::string> pfo_names;
    for (const ff::ParamSpec& p : pfo.params) pfo_names.insert(p.name);
    ff::ParamValues body_values, imprint_values;
    for (const auto& [name, v] : req.values) (pfo_names.count(name) ? body_values : imprint_values)[name] = v;

    const ff::TriMesh body_left = ff::pfo::render_finger(*req.host, pfo, body_values, ff::Side::Left);
    const ff::TriMesh body_right = ff::pfo::render_finger(*req.host, pfo, body_values, ff::Side::Right);
    const double cell = ff::ifm::section(s).cell_m;
    const HeightFieldSolid field_left = ff::ifm::height_field_of_mesh(*req.host, body_left, cell);
    const HeightFieldSolid field_right = ff::ifm::height_field_of_mesh(*req.host, body_right, cell);
    const ff::ifm::ImprintedPair imp = ff::ifm::imprint_pair(*req.host, s, *req.object, field_left, field_right, imprint_values);

    ff::FingerPair pair;
    pair.closed_travel_m = imp.closed_travel_m;
    pair.closed_shift_x_T_m = imp.closed_shift_x_T_m;
    pair.left = req.host->intersect_solids(body_left, ff::ifm::mesh_height_field_solid(kept_region(field_left, imp.left)),
                                     "pfo-ifm: the imprint cut into the left PFO finger");
    pair.right = req.host->intersect_solids(body_right, ff::ifm::mesh_height_field_solid(kept_region(field_right, imp.right)),
                                      "pfo-ifm: the imprint cut into the right PFO finger");
    return pair;
  }
};

const char* const kCaps[] = {"openscad", "script-parameters", "imprint", "internal-grasps", nullptr};

}  // namespace

FINGERFORGE_PLUGIN(FF_PLUGIN_FINGERS, "pfo-ifm", "0.1.0",
                   "PFO body from the scenario's OpenSCAD script with the object imprinted into it (co-design)", PfoIfm,
                   kCaps)
