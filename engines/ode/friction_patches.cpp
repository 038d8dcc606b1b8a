// Friction per patch of a pair's points (`friction_patch_deg`, off by default): one contact
// joint and one torsion motor per patch instead of two friction rows per point.
#include "friction_patch.hpp"

#include <cmath>

#include "friction_box.hpp"
#include "world.hpp"

namespace ff::ode {

// The first solve's friction: each point's axes (along its slip, else the plane's), and the
// patches with their bounds.
// Friction per patch (`friction_patch_deg`, off by default). A pair's points whose normals lie
// within that angle of the first one's form a patch. While every point of a patch has a bound
// from the step before (and it has three or more), its points take only their normal rows,
// and the patch's friction is one contact joint at its centre of pressure (weighted by those
// bounds; ODE's contact joint always has a normal row, made inert here by a huge CFM) and an
// angular motor about its normal. Three rows per point become one, plus four per patch: a pinch
// held on 8 points per finger has an LCP of 36 rows instead of 60, and the direct solver's
// cost grows with the cube of the rows.
//
// Its friction is a soft finger's (an elliptic limit surface). With F = μ Σ N_i and
// T = μ Σ N_i d_i (d_i: point i's distance from the centre across the normal), a patch that
// slips with velocity v at its centre and spin ω about its normal has the friction F² |v| / D
// against v and the torsion T² |ω| / D against ω, D = √(F² |v|² + T² ω²): maximum dissipation
// on (f/F)² + (τ/T)² = 1, so a pure slide has F, a pure spin about the centre T, and a spin about
// another point less of each. That is what the bounds are while it slips, the friction's first
// axis along the slip; a patch that sticks has the box F (each axis), T (as a point's pyramid,
// the box may hold up to √2 and both at once). The solve is checked against that, and taken
// again with the bounds of the motion it made, as for points (patch_holds).
void OdeWorld::plan_friction() {
  patches_.clear();
  members_.clear();
  role_.assign(points_.size(), kOwn);
  dir1_.resize(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    dir1_[i] = plane_axis(points_[i].n_W);
    aim_point(i, slip_velocity(points_[i]));
  }
  if (set_.patch_angle_rad <= 0) return;
  const double cos_max = std::cos(set_.patch_angle_rad);
  used_.assign(points_.size(), 0);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (used_[i]) continue;
    const ContactPoint& seed = points_[i];
    const std::size_t first = members_.size();
    bool warm = true;
    for (std::size_t j = i; j < points_.size() && points_[j].body_a == seed.body_a && points_[j].body_b == seed.body_b; ++j)
      if (!used_[j] && points_[j].n_W.dot(seed.n_W) >= cos_max) {
        used_[j] = 1;
        members_.push_back(j);
        if (bound_N_[j] < 0) warm = false;
      }
    const std::size_t count = members_.size() - first;
    if (!warm || count < 3) {  // a new point, or too few points to gain rows: friction per point
      members_.resize(first);
      continue;
    }
    Patch k;
    k.first = first;
    k.count = count;
    k.p_W = k.n_W = Vec3::Zero();
    double w_sum = 0;
    for (std::size_t m = first; m < first + count; ++m) {
      const ContactPoint& q = points_[members_[m]];
      const double w = bound_N_[members_[m]] + 1e-9;  // + ε: a patch without load is centred
      k.p_W += w * q.p_W;
      k.n_W += w * q.n_W;
      w_sum += w;
      role_[members_[m]] = kNoFriction;
    }
    k.p_W /= w_sum;
    k.n_W.normalize();
    k.dir_W = plane_axis(k.n_W);
    set_capacity(k);
    aim(k);
    patches_.push_back(k);
  }
  patch_fb_.assign(2 * patches_.size(), dJointFeedback{});
}

// Point j's offset from the patch's centre across its normal, and its length (the point's arm).
Vec3 OdeWorld::across(const Patch& k, std::size_t j) const {
  const Vec3 r = points_[j].p_W - k.p_W;
  return r - r.dot(k.n_W) * k.n_W;
}

void OdeWorld::set_capacity(Patch& k) {
  k.F_N = k.T_N_m = 0;
  for (std::size_t m = k.first; m < k.first + k.count; ++m) {
    const std::size_t j = members_[m];
    k.F_N += bound_N_[j];
    k.T_N_m += bound_N_[j] * arm(k, j);
  }
}

// The next solve's axes and bounds for the patch's motion now (body a's on b at its centre:
// tangential velocity v, spin w about the normal): the soft finger's friction of that slip,
// or, sticking, the box of the capacities. Returns whether it slips.
bool OdeWorld::aim(Patch& k) {
  const ContactPoint& p = points_[members_[k.first]];
  const Vec3 v = tangential_velocity(p.body_a, p.body_b, k.p_W, k.n_W);
  const double w = (angular_velocity(p.body_a) - angular_velocity(p.body_b)).dot(k.n_W);
  const bool slips = v.norm() > kSlip_m_s || (k.F_N > 0 && std::abs(w) * k.T_N_m / k.F_N > kSlip_m_s);
  k.dir_W = friction_axis(k.dir_W, v, k.n_W);
  k.friction_N = k.F_N;
  k.torsion_N_m = k.T_N_m;
  const double D = std::sqrt(k.F_N * k.F_N * v.squaredNorm() + k.T_N_m * k.T_N_m * w * w);
  if (slips && D > 0) {
    k.friction_N = k.F_N * k.F_N * v.norm() / D;
    k.torsion_N_m = k.T_N_m * k.T_N_m * std::abs(w) / D;
  }
  return slips;
}

void OdeWorld::add_patch_joints(std::size_t i) {
  Patch& k = patches_[i];
  patch_fb_[2 * i] = patch_fb_[2 * i + 1] = dJointFeedback{};
  if (!jointed_[members_[k.first]]) return;  // neither body moves (add_joint, for its points)
  const ContactPoint& p = points_[members_[k.first]];
  dBodyID b1 = p.body_a < 0 ? nullptr : bodies_[p.body_a], b2 = p.body_b < 0 ? nullptr : bodies_[p.body_b];
  k.reversed = b1 == nullptr;
  if (k.friction_N > 0) {
    dContact ct{};
    for (int a = 0; a < 3; ++a) {
      ct.geom.pos[a] = k.p_W[a];
      ct.geom.normal[a] = k.n_W[a];
      ct.fdir1[a] = k.dir_W[a];
    }
    ct.geom.depth = 0;
    ct.surface.mode = dContactSoftCFM | dContactFDir1;
    ct.surface.soft_cfm = kInertCfm;
    ct.surface.mu = k.friction_N;
    dJointID j = dJointCreateContact(world_, contact_group_, &ct);
    dJointAttach(j, b1, b2);
    dJointSetFeedback(j, &patch_fb_[2 * i]);
  }
  if (k.torsion_N_m > 0) {
    dJointID t = dJointCreateAMotor(world_, contact_group_);
    dJointAttach(t, b1, b2);
    dJointSetAMotorMode(t, dAMotorUser);
    dJointSetAMotorNumAxes(t, 1);
    dJointSetAMotorAxis(t, 0, 0, k.n_W.x(), k.n_W.y(), k.n_W.z());
    dJointSetAMotorParam(t, dParamVel, 0);
    dJointSetAMotorParam(t, dParamFMax, k.torsion_N_m);
    dJointSetFeedback(t, &patch_fb_[2 * i + 1]);
  }
}

// A patch's solved friction and torsion, and their share at each of its points as reported
// (contacts()): the friction in proportion to the points' normal forces, the torsion as
// forces across the arms in proportion to N_i r_i, so that the points' forces add up to the
// patch's force and, about its centre, to its torsion.
void OdeWorld::read_patch_forces() {
  for (std::size_t i = 0; i < patches_.size(); ++i) {
    Patch& k = patches_[i];
    const double s = k.reversed ? -1.0 : 1.0;
    const dJointFeedback &ff = patch_fb_[2 * i], &ft = patch_fb_[2 * i + 1];
    const Vec3 f = s * Vec3(ff.f1[0], ff.f1[1], ff.f1[2]);
    k.f_t_W = f - f.dot(k.n_W) * k.n_W;
    k.tau_N_m = s * k.n_W.dot(Vec3(ft.t1[0], ft.t1[1], ft.t1[2]));
    double n_sum = 0, nd2_sum = 0;
    for (std::size_t m = k.first; m < k.first + k.count; ++m) {
      const std::size_t j = members_[m];
      const double fn = std::max(0.0, raw_fn_[j]), d = arm(k, j);
      n_sum += fn;
      nd2_sum += fn * d * d;
    }
    if (n_sum <= 0) continue;
    for (std::size_t m = k.first; m < k.first + k.count; ++m) {
      const std::size_t j = members_[m];
      const double fn = std::max(0.0, raw_fn_[j]);
      const Vec3 r = across(k, j);
      contacts_[j].f_a_W += fn / n_sum * k.f_t_W;
      if (nd2_sum > 0) contacts_[j].f_a_W += k.tau_N_m * fn / nd2_sum * k.n_W.cross(r);
    }
  }
}

// Coulomb's law for a patch, from the normal forces just solved: no friction component above
// the bounds its motion now calls for (aim), and, slipping, friction and torsion at them.
// Within kTol of its capacities; the next solve, if any, has those bounds.
bool OdeWorld::patch_holds(std::size_t i) {
  Patch& k = patches_[i];
  const ContactPoint& p = points_[members_[k.first]];
  if (!jointed_[members_[k.first]]) return true;
  const double mu = desc_.mu_between(p.body_a, p.body_b);
  for (std::size_t m = k.first; m < k.first + k.count; ++m) {
    const std::size_t j = members_[m];
    bound_N_[j] = mu * std::max(0.0, raw_fn_[j]);
  }
  set_capacity(k);
  const double load = friction_box_load(k.f_t_W, k.dir_W, k.n_W), tau = std::abs(k.tau_N_m);  // in the solve's axes
  const bool slips = aim(k);
  const double slack_f = kTol * k.F_N + kTolAbs_N, slack_t = kTol * k.T_N_m + kTolAbs_N * kTolArm_m;
  bool off = load > k.friction_N + slack_f || tau > k.torsion_N_m + slack_t;
  if (slips) off = off || std::abs(k.f_t_W.norm() - k.friction_N) > slack_f || std::abs(tau - k.torsion_N_m) > slack_t;
  return !off;
}

}  // namespace ff::ode
