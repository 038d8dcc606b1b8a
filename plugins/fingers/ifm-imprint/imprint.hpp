// The imprint of an object into one finger (IFM). A parallel finger only moves along its
// closing axis x_F, so for the finger never to touch the object while it closes from open to
// the imprint pose, it must keep out of the object swept along x_F over that travel. Column
// by column (a layered depth image of the object seen along x_F, one column per height-field
// node) this is exact at the node spacing, and it handles internal grasps by itself: material
// behind a finger that sits inside the part is cut only where the travel would reach it.
//
// The raw cut is then made tolerant of pose error by growing the object's front surface A
// (the near end of the swept columns): a clearance (A eroded by a hemisphere of that radius),
// a guiding funnel (A eroded by a cone of the funnel angle out to the funnel width), and
// smoothing of the cut depth. Each step only ever removes finger material, so the object at
// the imprint pose never intersects the finger.
#pragma once
#include <string>

#include "fingerforge/sdk/fingers.hpp"
#include "height_field_solid.hpp"

namespace ff::ifm {

struct ImprintParams {
  double depth_m = 0.001;      ///< how far the finger closes past first contact
  double clearance_m = 0.0002;
  double funnel_angle_rad = 0.785398;  ///< funnel wall from the face plane; π/2: no funnel
  double funnel_width_m = 0.001;
  double smoothing_m = 0;      ///< radius of the box filter on the cut depth
  bool front_cut = true;       ///< false: this finger keeps its face (only the sweep's back cut)
  double min_wall_m = 0.001;
};

/// The object seen from one finger: the depth image of the object in the finger's frame at the
/// open gripper (x_F as the viewing axis), over the finger's nodes plus a margin of `margin`
/// nodes on each side (so that the clearance and the funnel see object just beyond the rim).
struct ObjectColumns {
  DepthImage image;  ///< image x = y_F, image y = z_F, depth = x_F
  int margin = 0;
  const std::vector<std::pair<double, double>>& at(int j, int k) const { return image.at(j + margin, k + margin); }
};

ObjectColumns object_columns(const FingerHost& host, const TriMesh& object_in_open_finger_frame, const HeightFieldSolid& base, int margin);

/// Travel from open to first contact of the base shape's front with the object (m); +inf when
/// no column of the footprint meets the object in front of the finger.
double first_contact(const ObjectColumns& cols, const HeightFieldSolid& base);

/// The finger after the imprint. `shift_m` moves the object along +x_F first (to centre it
/// between coupled fingers); `travel_m` is the distance from open to the imprint pose.
/// Throws InvalidDesign when a wall thinner than min_wall would remain.
HeightFieldSolid imprint(const HeightFieldSolid& base, const ObjectColumns& cols, double shift_m, double travel_m,
                         const ImprintParams& p, const std::string& finger_name);

/// The scenario's IFM section (`fingers.ifm:` or `fingers.ifm-imprint:`, optional), read by
/// the imprinting plugins: the height-field cell and overrides of the imprint's parameters.
struct IfmSpec {
  std::vector<ParamSpec> params;  ///< overrides of depth, clearance, funnel, smoothing, cut_left/right
  double cell_m = 0.0005;         ///< height-field resolution (`cell_mm`, 0.05–5)
};
IfmSpec section(const Scenario& s);

/// The parameters of the imprint (depth, clearance, funnel, smoothing, which fingers are cut)
/// with the scenario's fingers.ifm.parameters applied: what every imprinting generator offers.
/// `more` are a generator's own parameters (e.g. the base's size), overridable the same way.
std::vector<ParamSpec> imprint_parameters(const Scenario& s, const std::vector<ParamSpec>& more = {});

/// Both fingers imprinted at the imprint pose: the object at the nominal grasp, centred between
/// the coupled fingers so that both touch at the same travel, then closed `depth` further.
struct ImprintedPair {
  HeightFieldSolid left, right;
  double closed_travel_m = 0;     ///< open → imprint pose, per finger
  double closed_shift_x_T_m = 0;  ///< the object's shift along x_T that centres it
};
/// `values` holds imprint_parameters' values. Throws InvalidDesign when a finger closes on
/// nothing, the pose needs more stroke than the gripper has, or a wall would be too thin.
ImprintedPair imprint_pair(const FingerHost& host, const Scenario& s, const TriMesh& object, const HeightFieldSolid& base_left,
                           const HeightFieldSolid& base_right, const ParamValues& values);

}  // namespace ff::ifm
