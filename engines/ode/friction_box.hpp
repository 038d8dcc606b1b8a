// A contact's friction as ODE's direct solver takes it: two rows along a box's axes (d1 and
// n × d1), each bounded alone (a pyramid, not Coulomb's cone). The box's first axis follows the
// slip so that a slipping point's friction is μ·N against its slip, as Coulomb's law says.
#pragma once
#include <ode/ode.h>

#include <algorithm>
#include <cmath>

#include "fingerforge/sdk/engine.hpp"

namespace ff::ode {

/// A relative tangential speed above this is a slip (m/s).
inline constexpr double kSlip_m_s = 1e-4;

/// The larger of a friction force's components along a box's two axes (d1, n × d1).
inline double friction_box_load(const Vec3& f, const Vec3& d1, const Vec3& n) {
  return std::max(std::abs(f.dot(d1)), std::abs(f.dot(n.cross(d1))));
}

/// A friction box's first axis for the next solve: along the slip, kept while the contact
/// sticks; across the normal n.
inline Vec3 friction_axis(const Vec3& axis, const Vec3& slip, const Vec3& n) {
  const Vec3 d = slip.norm() > kSlip_m_s ? slip : axis;
  return (d - d.dot(n) * n).normalized();
}

/// ODE's own first tangent of a normal (dPlaneSpace): a new contact's first box axis.
inline Vec3 plane_axis(const Vec3& n_W) {
  dVector3 n{n_W.x(), n_W.y(), n_W.z()}, d1, d2;
  dPlaneSpace(n, d1, d2);
  return Vec3(d1[0], d1[1], d1[2]);
}

}  // namespace ff::ode
