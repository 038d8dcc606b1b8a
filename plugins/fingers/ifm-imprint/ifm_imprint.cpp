// ifm-imprint: the Imprint Finger Method. Each finger's base shape is imprinted with the
// object at the imprint pose (the nominal grasp), along its closing axis, then post-processed
// (clearance, funnel, smoothing) by the few numbers the optimizer varies. See imprint.hpp for
// the method and docs/plugins.md for the parameters.
#include "fingerforge/sdk/fingers.hpp"
#include "base_size.hpp"
#include "imprint.hpp"

namespace {

class IfmImprint final : public ff::FingerGenerator {
 public:
  std::vector<ff::ParamSpec> parameters(const ff::Scenario& s) const override {
    // the base's size: fixed at the scenario's base shapes unless fingers.ifm.parameters frees it
    return ff::ifm::imprint_parameters(s, ff::ifm::base_size_parameters(s));
  }

  ff::FingerPair generate(const ff::FingerRequest& req) const override {
    const ff::Scenario& s = *req.scenario;
    const double cell = ff::ifm::section(s).cell_m;
    const ff::ifm::ImprintedPair imp =
        ff::ifm::imprint_pair(*req.host, s, *req.object, ff::ifm::sized_base_field(s, ff::Side::Left, req.values, cell),
                              ff::ifm::sized_base_field(s, ff::Side::Right, req.values, cell), req.values);
    ff::FingerPair pair;
    pair.closed_travel_m = imp.closed_travel_m;
    pair.closed_shift_x_T_m = imp.closed_shift_x_T_m;
    pair.left = ff::ifm::mesh_height_field_solid(imp.left);
    pair.right = ff::ifm::mesh_height_field_solid(imp.right);
    return pair;
  }
};

const char* const kCaps[] = {"imprint", "any-closed-mesh", "internal-grasps", nullptr};
const char* const kAliases[] = {"ifm", nullptr};  // the scenario's `method: ifm`

}  // namespace

FINGERFORGE_PLUGIN_WITH_ALIASES(FF_PLUGIN_FINGERS, "ifm-imprint", "0.1.0",
                   "IFM: the object imprinted into each base finger along its closing axis, with clearance and funnel",
                   IfmImprint, kCaps, kAliases)
