#include "fingerforge/fingers.hpp"

namespace ff {

TriMesh finger_shape_mesh(const FingerShape& f) {
  if (f.kind == FingerShape::Kind::Block) {
    const Vec3 h(f.thickness_m / 2, f.width_m / 2, f.length_m / 2);
    Pose X = Pose::Identity();
    X.translation() = Vec3(-h.x(), 0, -h.z());
    return make_box_mesh(h, X);
  }
  Pose X = Pose::Identity();
  X.translation() = Vec3(-f.thickness_m / 2, 0, -f.length_m / 2);
  return make_cylinder_mesh(f.thickness_m / 2, f.length_m, 64, X);
}

void set_mounts(FingerPair& pair, const Scenario& s) {
  pair.mount_z_left_m = bounding_box(pair.left).min.z();
  pair.mount_z_right_m = bounding_box(pair.right).min.z();
  pair.tcp_depth_m = s.fingers.tcp_depth_m;
}

FingerPair base_fingers(const Scenario& s) {
  FingerPair p;
  p.left = finger_shape_mesh(s.fingers.left);
  p.right = finger_shape_mesh(s.fingers.right);
  p.description = "base shapes";
  p.method = "base";
  set_mounts(p, s);
  return p;
}

}  // namespace ff
