// FCL behind closed_clearance(): the only translation unit of core that includes FCL.
#include "fingerforge/clearance.hpp"

#include <memory>
#include <vector>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

namespace ff {
namespace {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

constexpr double kTravelTolerance_m = 1e-6;  // bisection of play and overlap

std::shared_ptr<Bvh> bvh_of(const TriMesh& m) {
  std::vector<fcl::Vector3d> v(m.vertices.begin(), m.vertices.end());
  std::vector<fcl::Triangle> t;
  t.reserve(m.triangles.size());
  for (const auto& tri : m.triangles) t.emplace_back(tri[0], tri[1], tri[2]);
  auto model = std::make_shared<Bvh>();
  model->beginModel(static_cast<int>(t.size()), static_cast<int>(v.size()));
  model->addSubModel(v, t);
  model->endModel();
  return model;
}

// The object fixed, one finger movable along its closing axis: each mesh's tree is built once.
class FingerAgainstObject {
 public:
  FingerAgainstObject(const std::shared_ptr<Bvh>& object, const Pose& X_TO, const TriMesh& finger, const Scenario& s,
                      Side side)
      : object_(object, fcl::Transform3d(X_TO.matrix())), finger_(bvh_of(finger)), s_(s), side_(side) {}

  bool collides_at(double travel_m) {
    finger_.setTransform(fcl::Transform3d(X_TF_closed(s_, side_, travel_m).matrix()));
    fcl::CollisionRequestd req;
    fcl::CollisionResultd res;
    fcl::collide(&object_, &finger_, req, res);
    return res.isCollision();
  }

  FingerClearance measure(double travel_m, double max_travel_m) {
    FingerClearance c;
    c.intersects = collides_at(travel_m);
    if (c.intersects) {
      // Back off until apart: double the step, then bisect [apart, touching].
      double touching = travel_m, step = kTravelTolerance_m;
      while (collides_at(travel_m - step) && step < 1.0) {
        touching = travel_m - step;
        step *= 2;
      }
      c.overlap_m = travel_m - bisect(travel_m - step, touching);
      return c;
    }
    fcl::DistanceRequestd req(true);
    fcl::DistanceResultd res;
    fcl::distance(&object_, &finger_, req, res);
    c.distance_m = res.min_distance;
    c.p_TO_nearest = res.nearest_points[0];  // FCL ≥ 0.6: world (here TCP) frame
    c.p_TF_nearest = res.nearest_points[1];
    if (collides_at(max_travel_m)) c.play_m = bisect(travel_m, max_travel_m) - travel_m;
    return c;
  }

 private:
  // The first travel in [apart, touching] where the finger touches the object, within tolerance.
  double bisect(double apart, double touching) {
    while (touching - apart > kTravelTolerance_m) {
      const double mid = 0.5 * (apart + touching);
      (collides_at(mid) ? touching : apart) = mid;
    }
    return touching;
  }

  fcl::CollisionObjectd object_, finger_;
  const Scenario& s_;
  Side side_;
};

}  // namespace

std::optional<PairClearance> closed_clearance(const Scenario& s, const TriMesh& object, const FingerPair& pair) {
  if (!std::isfinite(pair.closed_travel_m)) return std::nullopt;
  PairClearance pc;
  pc.travel_m = pair.closed_travel_m;
  pc.X_TO = s.X_OT_nominal.inverse();
  pc.X_TO.pretranslate(Vec3(pair.closed_shift_x_T_m, 0, 0));
  // A finger can close at most to the fully closed gripper: half the stroke from open.
  const double max_travel_m = std::max(pc.travel_m, s.gripper.stroke_m / 2);
  const std::shared_ptr<Bvh> object_bvh = bvh_of(object);  // one tree for both fingers
  pc.left = FingerAgainstObject(object_bvh, pc.X_TO, pair.left, s, Side::Left).measure(pc.travel_m, max_travel_m);
  pc.right = FingerAgainstObject(object_bvh, pc.X_TO, pair.right, s, Side::Right).measure(pc.travel_m, max_travel_m);
  return pc;
}

}  // namespace ff
