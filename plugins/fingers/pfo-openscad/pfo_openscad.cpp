// pfo-openscad: Parametrized Finger Optimization with the scenario's OpenSCAD script.
//
// The script draws one finger in its finger frame (mm): inner face at x = 0, body at x < 0,
// tip at z = 0, extending to z = −length. It is rendered twice, with `-D finger="left"` and
// `-D finger="right"`, plus `-D name=value` for every parameter declared under
// fingers.pfo.parameters in the scenario (name_mm / name_deg keys; see docs/plugins.md).
// Renders are cached by a hash of script text, definitions and OpenSCAD version.
#include "fingerforge/sdk/fingers.hpp"
#include "pfo_render.hpp"

namespace {

class PfoOpenscad final : public ff::FingerGenerator {
 public:
  std::vector<ff::ParamSpec> parameters(const ff::Scenario& s) const override {
    return ff::pfo::section(s, "pfo-openscad").params;
  }

  ff::FingerPair generate(const ff::FingerRequest& req) const override {
    const ff::pfo::PfoSpec pfo = ff::pfo::section(*req.scenario, "pfo-openscad");
    ff::FingerPair pair;
    pair.left = ff::pfo::render_finger(*req.host, pfo, req.values, ff::Side::Left);
    pair.right = ff::pfo::render_finger(*req.host, pfo, req.values, ff::Side::Right);
    return pair;
  }
};

const char* const kCaps[] = {"openscad", "script-parameters", nullptr};
const char* const kAliases[] = {"pfo", nullptr};  // the scenario's `method: pfo`

}  // namespace

FINGERFORGE_PLUGIN_WITH_ALIASES(FF_PLUGIN_FINGERS, "pfo-openscad", "0.1.0",
                   "PFO: the scenario's parametrized OpenSCAD finger script, rendered headless", PfoOpenscad, kCaps,
                                kAliases)
