// Each quality index against hand-computed cases (docs/quality.md, after the project brief).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "fingerforge/fingers.hpp"
#include "fingerforge/grasp_sets.hpp"
#include "fingerforge/quality.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

using namespace ff;

namespace {

GraspRecord record(Outcome o, const std::string& reason = "") {
  GraspRecord r;
  r.outcome = o;
  r.reason = reason;
  return r;
}

// The primitive wrenches as docs/quality.md defines them: per contact, the edges of its
// friction cone for a unit normal force, torques about the centre of mass divided by r.
std::vector<Eigen::Matrix<double, 6, 1>> primitive_wrenches(const std::vector<WrenchContact>& contacts, double mu, double r, int edges) {
  std::vector<Eigen::Matrix<double, 6, 1>> w;
  for (const auto& c : contacts) {
    const Vec3 n = c.n.normalized(), t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    for (int k = 0; k < edges; ++k) {
      const double a = 2 * std::numbers::pi * k / edges;
      const Vec3 f = n + mu * (std::cos(a) * t1 + std::sin(a) * t2);
      Eigen::Matrix<double, 6, 1> v;
      v << f, c.p_m.cross(f) / r;
      w.push_back(v);
    }
  }
  return w;
}

// The support function of the primitive wrenches, minimized over many directions: an upper
// bound of ε that converges to it — a direct computation independent of Qhull.
double epsilon_by_directions(const std::vector<WrenchContact>& contacts, double mu, double r, int edges) {
  const std::vector<Eigen::Matrix<double, 6, 1>> w = primitive_wrenches(contacts, mu, r, edges);
  auto h = [&](const Eigen::Matrix<double, 6, 1>& u) {
    double m = -1e9;
    for (const auto& v : w) m = std::max(m, u.dot(v));
    return m;
  };
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  auto random_unit = [&] {
    Eigen::Matrix<double, 6, 1> u;
    for (int k = 0; k < 6; ++k) u[k] = g(rng);
    return Eigen::Matrix<double, 6, 1>(u.normalized());
  };
  // Coarse: many random directions; fine: random-step descent on the sphere from the best
  // few, the step halving when no trial improves.
  std::vector<std::pair<double, Eigen::Matrix<double, 6, 1>>> seeds;
  for (int i = 0; i < 20000; ++i) {
    const auto u = random_unit();
    seeds.push_back({h(u), u});
  }
  std::sort(seeds.begin(), seeds.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  double best = 1e9;
  for (int s = 0; s < 20; ++s) {
    Eigen::Matrix<double, 6, 1> u = seeds[s].second;
    double hu = seeds[s].first;
    for (double step = 0.2; step > 1e-7;) {
      bool improved = false;
      for (int t = 0; t < 200 && !improved; ++t) {
        const Eigen::Matrix<double, 6, 1> v = (u + step * random_unit()).normalized();
        const double hv = h(v);
        if (hv < hu) {
          u = v;
          hu = hv;
          improved = true;
        }
      }
      if (!improved) step /= 2;
    }
    best = std::min(best, hu);
  }
  return std::max(0.0, best);
}

// ε the textbook way, as the reference: the whole 6-D hull of the primitive wrenches at once,
// joggled ("QJ": inputs moved by ~1e-11, so Qhull never needs to merge facets and never fails
// on nearly flat sets), and the nearest of all its facets.
double epsilon_by_whole_hull(const std::vector<WrenchContact>& contacts, double mu, double r, int edges) {
  std::vector<double> points;
  for (const auto& w : primitive_wrenches(contacts, mu, r, edges)) points.insert(points.end(), w.data(), w.data() + 6);
  qhT qh_qh;
  qhT* qh = &qh_qh;
  FILE* devnull = std::fopen("/dev/null", "w");
  qh_zero(qh, devnull);
  char options[] = "qhull QJ";
  double eps = -1;  // the reference's own failure shows as a mismatch
  if (qh_new_qhull(qh, 6, static_cast<int>(points.size() / 6), points.data(), False, options, nullptr, devnull) == 0) {
    eps = 1e9;
    facetT* facet;
    FORALLfacets eps = std::min(eps, -facet->offset);
    eps = std::max(eps, 0.0);
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(devnull);
  return eps;
}

// Four contacts on each of two opposite faces (x = ±a) of a box, pushing inwards.
std::vector<WrenchContact> box_pinch(double a, double s) {
  std::vector<WrenchContact> c;
  for (double sx : {-1.0, 1.0})
    for (double y : {-s, s})
      for (double z : {-s, s}) c.push_back({Vec3(sx * a, y, z), Vec3(-sx, 0, 0)});
  return c;
}

}  // namespace

TEST(QualityS, HeldOverValidGrasps) {
  std::vector<GraspRecord> r{record(Outcome::Success), record(Outcome::Misaligned), record(Outcome::Failure, "dropped: x"),
                             record(Outcome::Failure, "simulation: NaN")};
  const OutcomeCounts c = count_outcomes(r);
  EXPECT_EQ(c.held(), 2);
  EXPECT_EQ(c.simulation, 1);
  EXPECT_DOUBLE_EQ(held_fraction(c, 0), 2.0 / 3.0);  // the simulation failure is not counted
  EXPECT_DOUBLE_EQ(held_fraction(count_outcomes({}), 1.0), 1.0);
}

TEST(QualityQ, WeightedGeometricMean) {
  std::map<std::string, double> q{{"S", 0.5}, {"A", 0.8}, {"W", 0.1}, {"C", 0.0}};
  const std::map<std::string, double> w{{"S", 1}, {"A", 1}, {"W", 0.1}, {"C", 0}};
  const double expected = std::pow(std::pow(0.5, 1) * std::pow(0.8, 1) * std::pow(0.1, 0.1), 1 / 2.1);
  EXPECT_NEAR(objective(q, w), expected, 1e-12);  // C has weight 0: it drops out despite being 0
  q["A"] = 0;
  EXPECT_EQ(objective(q, w), 0.0);
}

TEST(QualityC, GreedyFilterOnAHandMadeList) {
  const Pose X0 = Pose::Identity();
  auto at = [](double x_mm, double rz_deg) {
    Pose X = Pose::Identity();
    X.translation() = Vec3(x_mm * 1e-3, 0, 0);
    X.linear() = Eigen::AngleAxisd(rz_deg * std::numbers::pi / 180, Vec3::UnitZ()).toRotationMatrix();
    return X;
  };
  // 0 and 0.5 mm are neighbours; 3 mm is distinct; 0 mm turned by 40° about the approach is distinct.
  const std::vector<Pose> g{X0, at(0.5, 0), at(3, 0), at(0, 40)};
  const CoverageRadii r;
  EXPECT_EQ(distinct_grasps(g, r), 3);
  EXPECT_DOUBLE_EQ(coverage(g, {true, false, false, true}, r), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(coverage(g, {false, true, true, true}, r), 1.0);  // each list is filtered on its own
}

TEST(QualityA, IdenticalPosesAlignPerfectlyAndKeptPerturbationDoesNot) {
  PerturbationSpec p;
  p.position_m = 0.003;
  p.angle_rad = 8 * std::numbers::pi / 180;
  const Pose X_exp = Pose::Identity();
  EXPECT_NEAR(alignment(std::vector<Pose>(50, X_exp), X_exp, p).A, 1.0, 1e-12);
  // the object keeps the perturbation: its pose in the TCP frame spreads as the grasps did
  std::vector<Pose> kept;
  for (const auto& g : perturbed_grasps(X_exp, {2000, p.position_m, p.angle_rad, "uniform"}, 11)) kept.push_back(g.X_OT.inverse());
  const Alignment a = alignment(kept, X_exp, p);
  EXPECT_LT(a.A, 0.06);
  EXPECT_NEAR(a.spread_mm, 2 * 3 / std::sqrt(12.0), 0.15);
}

TEST(QualityW, NoForceClosureIsZero) {
  EXPECT_EQ(ferrari_canny({}, 0.4, 0.02), 0.0);
  EXPECT_EQ(ferrari_canny({{Vec3(0.01, 0, 0), Vec3(-1, 0, 0)}}, 0.4, 0.02), 0.0);  // one contact
  // all contacts push the same way: the origin is outside the hull
  std::vector<WrenchContact> one_side;
  for (const auto& c : box_pinch(0.01, 0.005))
    if (c.n.x() < 0) one_side.push_back(c);
  EXPECT_EQ(ferrari_canny(one_side, 0.4, 0.02), 0.0);
  // frictionless opposite contacts cannot resist sideways forces
  EXPECT_EQ(ferrari_canny(box_pinch(0.01, 0.005), 0.0, 0.02), 0.0);
}

TEST(QualityW, SymmetricPinchMatchesDirectComputation) {
  for (double mu : {0.4, 0.8}) {
    const auto c = box_pinch(0.01, 0.005);
    const double eps = ferrari_canny(c, mu, 0.02);
    const double direct = epsilon_by_directions(c, mu, 0.02, 8);
    EXPECT_GT(eps, 0.0);
    EXPECT_LE(eps, direct + 1e-9) << mu;     // sampling bounds ε from above
    EXPECT_GT(eps, 0.99 * direct) << mu;     // and converges to it
  }
  // more friction, a larger ball
  EXPECT_GT(ferrari_canny(box_pinch(0.01, 0.005), 0.8, 0.02), ferrari_canny(box_pinch(0.01, 0.005), 0.4, 0.02));
}

// Random grasps, from force closure to none: ε equals the nearest facet of the whole hull.
TEST(QualityW, MatchesTheWholeHullOnRandomGrasps) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  int closed = 0;
  for (int trial = 0; trial < 150; ++trial) {
    std::vector<WrenchContact> c;
    const int count = 2 + trial % 11;
    for (int i = 0; i < count; ++i) {
      // points on a 10 mm sphere, normals inward and tilted at random (some push outward)
      const Vec3 p = Vec3(u(rng), u(rng), u(rng)).normalized() * 0.01;
      c.push_back({p, Vec3(-p.normalized() + 0.8 * Vec3(u(rng), u(rng), u(rng))).normalized()});
    }
    const double mu = trial % 3 == 0 ? 0.8 : 0.4;
    const double eps = ferrari_canny(c, mu, 0.02), whole = epsilon_by_whole_hull(c, mu, 0.02, 8);
    EXPECT_NEAR(eps, whole, 1e-8) << "trial " << trial << ", " << count << " contacts";
    closed += whole > 1e-6;
  }
  EXPECT_GT(closed, 40);  // the set exercises force closure, not only its absence
  EXPECT_LT(closed, 140);
}

// A bracket hold from the imprint fingers: 13 contacts on two nearly flat faces, 8 of them with
// the same normal to 6 digits. Qhull's whole hull with facet merging ends in a "wide merge"
// error on this set, which used to score this held grasp ε = 0.
TEST(QualityW, NearlyFlatFingerFacesKeepTheirEpsilon) {
  const std::vector<WrenchContact> c{
      {Vec3(5.921607e-03, -3.032723e-03, -8.481220e-03), Vec3(-0.986599, -0.135950, -0.090225)},
      {Vec3(3.674787e-03, -1.530698e-03, 1.399592e-02), Vec3(-0.934208, -0.128952, -0.332606)},
      {Vec3(4.894329e-03, -2.948844e-03, 2.804708e-03), Vec3(-0.986599, -0.135950, -0.090227)},
      {Vec3(4.886434e-03, 1.285494e-03, -3.391569e-03), Vec3(-0.987920, -0.127885, -0.087520)},
      {Vec3(5.218531e-03, 2.175243e-03, -8.401362e-03), Vec3(-0.986599, -0.135950, -0.090225)},
      {Vec3(4.444423e-03, -2.708637e-03, 7.447090e-03), Vec3(-0.987920, -0.127885, -0.087520)},
      {Vec3(5.275338e-03, -2.890931e-03, -1.512583e-03), Vec3(-0.986599, -0.135950, -0.090225)},
      {Vec3(5.459650e-03, -1.728105e-03, -5.286025e-03), Vec3(-0.986599, -0.135950, -0.090225)},
      {Vec3(-1.151244e-03, -2.223789e-03, 1.320380e-02), Vec3(0.987921, 0.127885, 0.087509)},
      {Vec3(-1.042000e-03, -2.241867e-03, 1.220977e-02), Vec3(0.987921, 0.127885, 0.087509)},
      {Vec3(2.571577e-04, -3.256472e-03, -9.586672e-04), Vec3(0.987921, 0.127885, 0.087509)},
      {Vec3(3.487089e-04, -3.276841e-03, -1.954260e-03), Vec3(0.987921, 0.127885, 0.087509)},
      {Vec3(8.122786e-04, -3.621832e-03, -6.675603e-03), Vec3(0.987921, 0.127885, 0.087509)}};
  const double eps = ferrari_canny(c, 0.4, 0.06), whole = epsilon_by_whole_hull(c, 0.4, 0.06, 8);
  EXPECT_GT(whole, 0.01);
  EXPECT_NEAR(eps, whole, 1e-8);
  EXPECT_LE(eps, epsilon_by_directions(c, 0.4, 0.06, 8) + 1e-12);  // any direction bounds ε from above
}

TEST(QualityT, BlockMatchesClosedFormAndRoundMatchesPiD3) {
  FingerShape block;
  block.thickness_m = 0.010;  // h, along the force
  block.width_m = 0.020;      // b
  block.length_m = 0.050;
  const TriMesh b = finger_shape_mesh(block);
  const Section s = section_at(b, -0.030);
  EXPECT_NEAR(s.I_m4, 0.020 * std::pow(0.010, 3) / 12, 1e-15);
  EXPECT_NEAR(s.c_m, 0.005, 1e-12);
  const double F = 50, zc = -0.010;
  const Stress st = finger_stress(b, F, zc);
  const double M = F * (zc - (-0.050));
  EXPECT_NEAR(st.max_Pa, 6 * M / (0.020 * 0.010 * 0.010), 1e-3 * st.max_Pa);
  EXPECT_NEAR(st.at_z_m, -0.050, 1e-6);  // at the mount

  FingerShape round;
  round.kind = FingerShape::Kind::Round;
  round.thickness_m = round.width_m = 0.010;
  round.length_m = 0.050;
  const Stress sr = finger_stress(finger_shape_mesh(round), F, zc);
  EXPECT_NEAR(sr.max_Pa, 32 * M / (std::numbers::pi * std::pow(0.010, 3)), 0.01 * sr.max_Pa);  // 64-gon
}

TEST(QualityV, VolumeOfExactSolids) {
  FingerShape block;
  block.thickness_m = 0.010;
  block.width_m = 0.020;
  block.length_m = 0.050;
  EXPECT_NEAR(signed_volume(finger_shape_mesh(block)), 1e-5, 1e-12);
  // V = 1 − (vl + vr)/V_limit: two such blocks (20 cm³) against the default 200 cm³, and a
  // round finger of 10 mm × 50 mm beside one (3.93 cm³), and fingers beyond the limit: 0
  FingerPair pair;
  pair.left = pair.right = finger_shape_mesh(block);
  EXPECT_NEAR(volume_index(finger_volume(pair), 200e-6), 0.9, 1e-9);
  FingerShape round;
  round.kind = FingerShape::Kind::Round;
  round.thickness_m = round.width_m = 0.010;
  round.length_m = 0.050;
  pair.right = finger_shape_mesh(round);
  const double v_round = signed_volume(pair.right);
  EXPECT_NEAR(v_round, M_PI * 0.005 * 0.005 * 0.050, 0.02 * v_round);  // a polygonal cylinder, within 2 %
  EXPECT_NEAR(volume_index(finger_volume(pair), 200e-6), 1 - (1e-5 + v_round) / 200e-6, 1e-12);
  EXPECT_EQ(volume_index(finger_volume(pair), 5e-6), 0.0);
}

TEST(QualityW, MeanOverHeldGraspsWhateverTheThreadCount) {
  // 40 held grasps, each a box pinch shifted and tilted differently, and 10 dropped ones
  FingerShape block;
  block.thickness_m = block.width_m = 0.010;
  block.length_m = 0.050;
  GraspModel m;
  m.object = make_box_mesh(Vec3(0.01, 0.01, 0.01));
  m.object_mass = mass_properties(m.object, 0.05);
  m.fingers.left = m.fingers.right = finger_shape_mesh(block);
  Scenario s;
  std::vector<GraspRecord> records;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  double radius = 0;
  for (const Vec3& v : m.object.vertices) radius = std::max(radius, (v - m.object_mass.p_com).norm());
  double sum = 0;
  for (int i = 0; i < 50; ++i) {
    GraspRecord r = record(i % 5 == 4 ? Outcome::Failure : Outcome::Success, i % 5 == 4 ? "failure: dropped" : "");
    r.X_OT_grasp = make_pose(Vec3(0.001 * i, 0, 0), Vec3::Zero());
    for (const auto& c : box_pinch(0.01, 0.002 + 0.003 * std::abs(u(rng)))) {
      Contact k;
      k.body_a = kObjectBody;
      k.body_b = c.n.x() < 0 ? 3 : 4;
      k.p_W = c.p_m + Vec3(0, 0.002 * u(rng), 0.002 * u(rng));
      k.n_W = (c.n + Vec3(0, 0.2 * u(rng), 0.2 * u(rng))).normalized();
      r.contacts_at_hold.push_back(k);
    }
    if (r.held()) sum += ferrari_canny(wrench_contacts(r, m.object_mass.p_com), s.material.mu_finger_object, radius);
    records.push_back(r);
  }
  const double W1 = evaluate_quality(s, m, records, {}, Pose::Identity(), 1).index.at("W");
  const double W2 = evaluate_quality(s, m, records, {}, Pose::Identity(), 2).index.at("W");
  EXPECT_GT(W1, 0.0);
  EXPECT_EQ(W1, W2);  // bit for bit
  EXPECT_NEAR(W1, sum / 40, 1e-15);
}

// quality.objective "aligned": the aligned share of the evaluation set leads and Q only breaks
// ties, so one more aligned grasp beats any gain in Q; "paper" is Q itself.
TEST(QualityObjective, AlignedShareLeadsAndQOnlyBreaksTies) {
  EXPECT_EQ(design_score("paper", 0.4, 3, 10), 0.4);
  EXPECT_GT(design_score("aligned", 0.0, 4, 10), design_score("aligned", 1.0, 3, 10));
  EXPECT_GT(design_score("aligned", 0.6, 3, 10), design_score("aligned", 0.5, 3, 10));
  EXPECT_DOUBLE_EQ(design_score("aligned", 1.0, 10, 10), 1.0);
  EXPECT_DOUBLE_EQ(design_score("aligned", 0.0, 0, 10), 0.0);
  EXPECT_NEAR(design_score("aligned", 0.5, 5, 10), 5.25 / 10.5, 1e-15);
  EXPECT_THROW(design_score("best", 0.5, 5, 10), std::invalid_argument);
}
