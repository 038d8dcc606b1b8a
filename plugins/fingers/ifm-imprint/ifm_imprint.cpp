// ifm-imprint: the Imprint Finger Method. Each finger's base shape is imprinted with the
// object at the imprint pose (the nominal grasp), along its closing axis, then post-processed
// (clearance, funnel, smoothing) by the few numbers the optimizer varies. See imprint.hpp for
// the method and docs/plugins.md for the parameters.
#include <cmath>
#include <numbers>

#include "fingerforge/fingers_api.hpp"
#include "fingerforge/finger_design.hpp"
#include "fingerforge/plugin_api.hpp"
#include "imprint.hpp"

namespace {

using ff::ParamSpec;

class IfmImprint final : public ff::FingerGenerator {
 public:
  std::vector<ParamSpec> parameters(const ff::Scenario& s) const override {
    std::vector<ParamSpec> d{
        {"depth", "mm", 1.0, 0.0, 5.0, false},          // closing past first contact
        {"clearance", "mm", 0.2, 0.0, 2.0, false},      // object grown by this before cutting
        {"funnel_angle", "deg", 45.0, 10.0, 90.0, false},  // funnel wall from the face plane; 90: none
        {"funnel_width", "mm", 1.0, 0.0, 5.0, false},   // how far the funnel reaches around the imprint
        {"smoothing", "mm", 0.0, 0.0, 3.0, false},      // box-filter radius on the cut depth
        {"cut_left", "", 1.0, 0.0, 1.0, true},          // 1: the left finger gets a cut-out
        {"cut_right", "", 1.0, 0.0, 1.0, true},
    };
    return ff::apply_overrides(d, s.fingers.ifm.params, s.file.string() + ": fingers.ifm.parameters");
  }

  ff::FingerPair generate(const ff::FingerRequest& req) const override {
    const ff::Scenario& s = *req.scenario;
    const auto& v = req.values;
    ff::ifm::ImprintParams p;
    p.depth_m = v.at("depth") * 1e-3;
    p.clearance_m = v.at("clearance") * 1e-3;
    p.funnel_angle_rad = v.at("funnel_angle") * std::numbers::pi / 180;
    p.funnel_width_m = v.at("funnel_width") * 1e-3;
    p.smoothing_m = v.at("smoothing") * 1e-3;
    p.min_wall_m = s.fingers.min_wall_m;
    const double cell = s.fingers.ifm.cell_m;
    const int margin = static_cast<int>(std::ceil((p.clearance_m + p.funnel_width_m) / cell)) + 1;

    struct Side {
      ff::Side side;
      const ff::FingerShape* shape;
      ff::ifm::HeightFieldSolid base;
      ff::ifm::ObjectColumns cols;
      double contact = 0;
    };
    Side sides[2] = {{ff::Side::Left, &s.fingers.left, {}, {}, 0}, {ff::Side::Right, &s.fingers.right, {}, {}, 0}};
    const ff::Pose X_TO = s.X_OT_nominal.inverse();
    for (Side& sd : sides) {
      sd.base = ff::ifm::base_height_field(*sd.shape, cell);
      ff::TriMesh obj = *req.object;
      ff::transform(obj, ff::X_TF_open(s, sd.side).inverse() * X_TO);
      sd.cols = ff::ifm::object_columns(obj, sd.base, margin);
      sd.contact = ff::ifm::first_contact(sd.cols, sd.base);
      if (!std::isfinite(sd.contact))
        throw ff::InvalidDesign(std::string("at the imprint pose (the nominal grasp) the ") + ff::to_string(sd.side) +
                                " finger closes on nothing: no part of the object lies ahead of its face");
    }
    // Coupled fingers close together: centre the object between them so both touch at the same
    // travel, then close `depth` further.
    const double centre = 0.5 * (sides[0].contact + sides[1].contact);
    const double travel = centre + p.depth_m;
    if (travel > s.gripper.stroke_m / 2 + 1e-9)
      throw ff::InvalidDesign("the imprint pose needs " + std::to_string(travel * 2e3) + " mm of stroke; the gripper has " +
                              std::to_string(s.gripper.stroke_m * 1e3) + " mm");
    ff::FingerPair pair;
    pair.closed_travel_m = travel;
    pair.closed_shift_x_T_m = centre - sides[0].contact;  // the left finger's +x_F is +x_T
    for (Side& sd : sides) {
      ff::ifm::ImprintParams ps = p;
      ps.front_cut = v.at(sd.side == ff::Side::Left ? "cut_left" : "cut_right") >= 0.5;
      const auto solid = ff::ifm::imprint(sd.base, sd.cols, centre - sd.contact, travel, ps, ff::to_string(sd.side));
      (sd.side == ff::Side::Left ? pair.left : pair.right) = ff::ifm::mesh_height_field_solid(solid);
    }
    return pair;
  }
};

const char* const kCaps[] = {"imprint", "any-closed-mesh", "internal-grasps", nullptr};

}  // namespace

FINGERFORGE_PLUGIN(FF_PLUGIN_FINGERS, "ifm-imprint", "0.1.0",
                   "IFM: the object imprinted into each base finger along its closing axis, with clearance and funnel",
                   IfmImprint, kCaps)
