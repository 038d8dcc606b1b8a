// The contact geometry of solids (solid_field.hpp, field_contacts.hpp) against exact answers:
// FCL's exact mesh distances as the independent reference for the fields' depths and normals,
// and analytic sphere- and cylinder-on-plane contacts.
#include <gtest/gtest.h>

#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <numbers>
#include <random>

#include "fingerforge/field_contacts.hpp"
#include "fingerforge/solid_field.hpp"

using namespace ff;

namespace {

TriMesh uv_sphere(double r, int seg, int rings) {
  TriMesh m;
  m.vertices.push_back(Vec3(0, 0, -r));
  for (int i = 1; i < rings; ++i) {
    const double th = std::numbers::pi * i / rings - std::numbers::pi / 2;
    for (int j = 0; j < seg; ++j) {
      const double ph = 2 * std::numbers::pi * j / seg;
      m.vertices.push_back(r * Vec3(std::cos(th) * std::cos(ph), std::cos(th) * std::sin(ph), std::sin(th)));
    }
  }
  m.vertices.push_back(Vec3(0, 0, r));
  auto at = [&](int i, int j) { return 1 + (i - 1) * seg + (j % seg); };
  const int top = static_cast<int>(m.vertices.size()) - 1;
  for (int j = 0; j < seg; ++j) m.triangles.push_back({0, at(1, j + 1), at(1, j)});
  for (int i = 1; i < rings - 1; ++i)
    for (int j = 0; j < seg; ++j) {
      m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  for (int j = 0; j < seg; ++j) m.triangles.push_back({top, at(rings - 1, j), at(rings - 1, j + 1)});
  return m;
}

// Exact unsigned distance from p to the mesh surface and the nearest point, by FCL (a BVH of
// the triangles against a point-sized sphere).
struct Exact {
  double distance;
  Vec3 nearest;
};
class FclReference {
 public:
  explicit FclReference(const TriMesh& m) : bvh_(std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>()) {
    std::vector<fcl::Vector3d> v(m.vertices.begin(), m.vertices.end());
    std::vector<fcl::Triangle> t;
    for (const auto& tri : m.triangles) t.emplace_back(tri[0], tri[1], tri[2]);
    bvh_->beginModel();
    bvh_->addSubModel(v, t);
    bvh_->endModel();
  }
  Exact at(const Vec3& p) const {
    fcl::CollisionObjectd mesh(bvh_), point(std::make_shared<fcl::Sphered>(1e-9));
    point.setTranslation(p);
    fcl::DistanceRequestd req(true);
    fcl::DistanceResultd res;
    fcl::distance(&mesh, &point, req, res);
    return {res.min_distance + 1e-9, res.nearest_points[0]};
  }

 private:
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> bvh_;
};

double angle_deg(const Vec3& a, const Vec3& b) { return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / std::numbers::pi; }

}  // namespace

TEST(SolidField, DepthAndNormalAgreeWithFclExactDistance) {
  // a fine cylinder (Ø 20 mm, 360 facets), points from 0.3 mm inside to 0.3 mm outside its
  // side, away from the caps: the depths contacts have (at rest ~0.05 mm). Measured deeper:
  // at 0.45–0.5 mm OpenVDB's interior values are off by up to 0.009 mm and the gradient by up
  // to 3.4° (docs/engines.md).
  const TriMesh m = make_cylinder_mesh(0.01, 0.02, 360);
  const auto f = SolidField::build(m, FieldSettings{});
  const FclReference ref(m);
  SolidField::Probe probe(*f);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ang(0, 2 * std::numbers::pi), rad(0.0097, 0.0103), z(-0.005, 0.005);
  double worst_depth = 0, worst_angle = 0;
  for (int i = 0; i < 500; ++i) {
    const double a = ang(rng), r = rad(rng);
    const Vec3 p(r * std::cos(a), r * std::sin(a), z(rng));
    const Exact e = ref.at(p);
    const bool inside = std::hypot(p.x(), p.y()) < 0.01 * std::cos(std::numbers::pi / 360);  // inside the polygon's incircle
    const bool outside = std::hypot(p.x(), p.y()) > 0.01;
    if (!inside && !outside) continue;  // between a facet and its circle: sign unknown to this test
    const double exact_phi = inside ? -e.distance : e.distance;
    worst_depth = std::max(worst_depth, std::abs(probe.phi(p) - exact_phi));
    // the depth against FCL's exact distance to the mesh, the normal against the cylinder's
    // analytic (radial) one
    const double ang_err = angle_deg(probe.gradient(p), Vec3(p.x(), p.y(), 0));
    worst_angle = std::max(worst_angle, ang_err);
  }
  EXPECT_LE(worst_depth * 1e3, 0.02) << "mm";
  EXPECT_LE(worst_angle, 0.5) << "deg";
}

// A box of half extents h whose every face is an n × n grid of quads (2n² triangles per face),
// outward-oriented: the same solid as make_box_mesh, meshed finely.
TriMesh fine_box(const Vec3& h, int n) {
  TriMesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int base = static_cast<int>(m.vertices.size());
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          Vec3 p;
          p[axis] = sign * h[axis];
          p[u] = h[u] * (2.0 * i / n - 1);
          p[v] = h[v] * (2.0 * j / n - 1);
          m.vertices.push_back(p);
        }
      auto at = [&](int i, int j) { return base + i * (n + 1) + j; };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          // u × v = +axis: counter-clockwise seen from outside on the + face
          if (sign > 0) {
            m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
          } else {
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
            m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
          }
        }
    }
  return m;
}

TEST(SolidField, SampleDensityDoesNotDependOnTheTriangulation) {
  // 20 × 10 × 4 mm: 640 mm² of surface, 1 mm spacing. Meshed as 12 triangles and with each
  // face 80 × 80 quads (12 800 triangles per face, down to 0.006 mm² each).
  const Vec3 h(0.010, 0.005, 0.002);
  const TriMesh coarse = make_box_mesh(h), fine = fine_box(h, 80);
  ASSERT_NEAR(signed_volume(fine), signed_volume(coarse), 1e-12);
  const FieldSettings set;
  const auto a = SolidField::build(coarse, set), b = SolidField::build(fine, set);
  auto area = [](const SolidField& f) {
    double sum = 0;
    for (const SurfaceSample& s : f.samples()) sum += s.area_m2;
    return sum;
  };
  EXPECT_NEAR(area(*a), 640e-6, 1e-12);
  EXPECT_NEAR(area(*b), 640e-6, 1e-12);
  // about one sample per spacing² either way (the merge's cubes do not line up with the faces'
  // edges, so the fine mesh gets up to a few more per face)
  EXPECT_GE(a->samples().size(), 600u);
  EXPECT_LE(a->samples().size(), 700u);
  EXPECT_LE(b->samples().size(), static_cast<std::size_t>(1.5 * 640)) << "fine mesh: " << b->samples().size() << " samples";
  // every merged sample lies on the surface and keeps its face's normal
  for (const SurfaceSample& s : b->samples()) {
    const Vec3 r = s.p_B.cwiseAbs().cwiseQuotient(h);
    int axis = 0;
    r.maxCoeff(&axis);
    ASSERT_NEAR(r[axis], 1.0, 1e-9);
    ASSERT_NEAR(s.n_B[axis], s.p_B[axis] > 0 ? 1.0 : -1.0, 1e-12);
  }
}

// φ and its gradient come from one read of a cell's 8 voxels through the leaf table
// (solid_field.cpp), which must give the voxels OpenVDB's sampler reads one by one through
// OpenVDB's accessor: everywhere in and around a solid, at the cells inside one of the grid's
// 8³-voxel leaves and at those that straddle two, four or eight of them (1 in 8 per axis).
// phi() is OpenVDB's sampler on that cell read, so it gives the accessor's value bit for bit.
TEST(SolidField, OneCellReadGivesWhatTheSamplerReads) {
  const TriMesh m = make_box_mesh(Vec3(0.01, 0.005, 0.02));
  const FieldSettings set;
  const auto f = SolidField::build(m, set);
  SolidField::Probe probe(*f);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1), frac(0, 1);
  std::uniform_int_distribution<int> pick(0, 3);
  const double h = set.voxel_m;
  int straddling = 0;
  for (int i = 0; i < 20000; ++i) {
    // near the surface (within the fine band) or anywhere around the box
    Vec3 p = i % 2 ? Vec3(0.012 * u(rng), 0.007 * u(rng), 0.022 * u(rng))
                   : Vec3(u(rng) > 0 ? 0.01 : -0.01, 0.005 * u(rng), 0.02 * u(rng)) + 0.0004 * Vec3(u(rng), u(rng), u(rng));
    if (i % 4 == 0) {
      // move p into a cell whose lowest voxel is the last of its leaf on some axes
      const int axes = pick(rng);
      for (int a = 0; a < 3; ++a) {
        if (!(axes & (1 << a)) && axes != 3) continue;
        const double q = std::floor(p[a] / h);
        const double last = q - std::fmod(std::fmod(q, 8.0) + 8.0, 8.0) + 7;  // the leaf's last voxel on that axis
        p[a] = (last + frac(rng)) * h;
      }
      ++straddling;
    }
    const double one_read = probe.phi_cell(p);
    const Vec3 cell_g = probe.cell_gradient();
    // OpenVDB's sampler interpolates in float (the grid's value type): 1e-9 m is its rounding
    // on values below the band's width; a voxel read from the wrong place is off by microns
    const double through_grid = probe.phi_through_grid(p);
    ASSERT_EQ(probe.phi(p), through_grid) << p.transpose();
    ASSERT_NEAR(one_read, through_grid, 1e-9) << p.transpose();
    // its gradient from the same cell (the contact walks' way): the interpolant's own derivative,
    // by central differences within the cell (1 µm either side; the sampler's float rounding
    // makes them good to ~1e-3)
    for (int a = 0; a < 3; ++a) {
      const double e = 1e-6, x = p[a] / h - std::floor(p[a] / h);
      if (x * h < 2 * e || (1 - x) * h < 2 * e) continue;  // too near the cell's face
      Vec3 d = Vec3::Zero();
      d[a] = e;
      ASSERT_NEAR(cell_g[a], (probe.phi(p + d) - probe.phi(p - d)) / (2 * e), 2e-3) << "axis " << a << " at " << p.transpose();
    }
  }
  EXPECT_GT(straddling, 4000);
}

TEST(SolidField, LowerBoundNeverExceedsTheDistance) {
  const TriMesh m = make_box_mesh(Vec3(0.01, 0.005, 0.02));
  const auto f = SolidField::build(m, FieldSettings{});
  const FclReference ref(m);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.04, 0.04);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const bool inside = std::abs(p.x()) < 0.01 && std::abs(p.y()) < 0.005 && std::abs(p.z()) < 0.02;
    const double phi = inside ? -ref.at(p).distance : ref.at(p).distance;
    ASSERT_LE(f->lower_bound(p), phi + 1e-9) << p.transpose();
  }
}

TEST(SolidField, CacheReturnsTheSameFieldAndFreesUnusedOnes) {
  const TriMesh m = make_cylinder_mesh(0.01, 0.02, 32);
  FieldSettings s;
  auto a = cached_solid_field(m, s), b = cached_solid_field(m, s);
  EXPECT_EQ(a.get(), b.get());
  std::weak_ptr<const SolidField> weak = a;
  a.reset();
  b.reset();
  EXPECT_FALSE(weak.expired());  // among the recently used
  for (int i = 0; i < 12; ++i) {
    FieldSettings other;
    other.sample_spacing_m = 0.0011 + 0.0001 * i;
    cached_solid_field(m, other);
  }
  EXPECT_TRUE(weak.expired());
}

namespace {
// The manifold between a solid at X_WS and a slab whose top face is the plane through the
// origin with normal n = R·z.
std::vector<ContactPoint> on_plane(const TriMesh& solid, const Pose& X_WS, const Mat3& R) {
  ModelDesc d;
  BodyDesc slab;
  slab.role = BodyRole::Fixture;
  slab.dynamic = false;
  slab.X_WB.linear() = R;
  d.bodies.push_back(slab);
  BodyDesc o;
  o.role = BodyRole::Object;
  o.X_WB = X_WS;
  d.bodies.push_back(o);
  const auto model = contact_model_for(d, {cached_solid_field(make_box_mesh(Vec3(0.03, 0.03, 0.005), make_pose(Vec3(0, 0, -0.005), Vec3::Zero())), FieldSettings{}),
                                           cached_solid_field(solid, FieldSettings{})});
  auto q = model->make_query();
  std::vector<ContactPoint> out;
  q->find({slab.X_WB, X_WS}, true, out);
  return out;
}
}  // namespace

TEST(FieldContacts, SphereAndCylinderOnAPlaneGiveTheAnalyticNormalAndDepth) {
  const double r = 0.01, depth = 0.0001;
  for (double tilt_deg : {0.0, 20.0}) {
    SCOPED_TRACE(tilt_deg);
    const Mat3 R = Eigen::AngleAxisd(tilt_deg * std::numbers::pi / 180, Vec3::UnitX()).toRotationMatrix();
    const Vec3 n = R * Vec3::UnitZ();
    const TriMesh shapes[2] = {uv_sphere(r, 360, 180), make_cylinder_mesh(r, 0.02, 360, make_pose(Vec3::Zero(), Vec3(0, std::numbers::pi / 2, 0)))};
    for (const TriMesh& shape : shapes) {
      Pose X = Pose::Identity();
      X.linear() = R;
      X.translation() = n * (r - depth);
      const auto c = on_plane(shape, X, R);
      ASSERT_FALSE(c.empty());
      const ContactPoint* deepest = &c[0];
      for (const auto& p : c) {
        if (p.depth_m > deepest->depth_m) deepest = &p;
        // from the slab (a, body 0) into... b is the solid: the normal points from b into a
        // patch points: the curved surface turns by up to asin(a/r) at the patch's rim, a = √(2rδ)
        EXPECT_LE(angle_deg(-p.n_W, n), std::asin(std::sqrt(2 * r * depth) / r) * 180 / std::numbers::pi + 0.5);
      }
      EXPECT_LE(angle_deg(-deepest->n_W, n), 0.5);
      EXPECT_NEAR(deepest->depth_m * 1e3, depth * 1e3, 0.02);
    }
  }
}

namespace {
// A static fixture (body 0) and a free object (body 1) at the origin.
ModelDesc fixture_and_object() {
  ModelDesc d;
  BodyDesc slab;
  slab.role = BodyRole::Fixture;
  slab.dynamic = false;
  d.bodies.push_back(slab);
  BodyDesc o;
  o.role = BodyRole::Object;
  d.bodies.push_back(o);
  return d;
}
// A 60 × 60 × 10 mm slab whose top face is z = 0.
std::shared_ptr<const SolidField> slab_field() {
  return cached_solid_field(make_box_mesh(Vec3(0.03, 0.03, 0.005), make_pose(Vec3(0, 0, -0.005), Vec3::Zero())), FieldSettings{});
}
// The slab and a free cylinder of radius r, 20 mm long, its axis along x.
std::shared_ptr<const ContactModel> slab_and_cylinder(double r) {
  return contact_model_for(fixture_and_object(),
                           {slab_field(), cached_solid_field(make_cylinder_mesh(r, 0.02, 72, make_pose(Vec3::Zero(), Vec3(0, std::numbers::pi / 2, 0))),
                                                             FieldSettings{})});
}
// Two finds' points, to the bit: position, normal, depth and the sample each came from.
void expect_same_points(const std::vector<ContactPoint>& a, const std::vector<ContactPoint>& b, int step) {
  ASSERT_EQ(a.size(), b.size()) << "step " << step;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].p_W, b[i].p_W) << "step " << step << " point " << i;
    EXPECT_EQ(a[i].n_W, b[i].n_W) << "step " << step << " point " << i;
    EXPECT_EQ(a[i].depth_m, b[i].depth_m) << "step " << step << " point " << i;
    EXPECT_EQ(a[i].feature, b[i].feature) << "step " << step << " point " << i;
  }
}
// A reused query's contacts at X_WB against a fresh query's, to the bit; returns whether any.
bool same_as_a_fresh_query(const ContactModel& model, ContactQuery& reused, const std::vector<Pose>& X_WB, int step) {
  std::vector<ContactPoint> a, b;
  reused.find(X_WB, false, a);
  model.make_query()->find(X_WB, false, b);
  expect_same_points(a, b, step);
  return !a.empty();
}
}  // namespace

// A query reused step after step (it keeps near lists of the samples close to the other field,
// field_contacts.cpp) returns exactly what a fresh query returns at every pose: a cylinder
// pressed into a slab wanders in steps of 0.005–0.05 mm and 0.005–0.05° (a held part, and one
// sliding) and, every 40 steps, jumps 2 mm (the lists must be rebuilt).
TEST(FieldContacts, AReusedQueryFindsWhatAFreshOneFinds) {
  const auto model = slab_and_cylinder(0.01);
  auto reused = model->make_query();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Pose X_WO = make_pose(Vec3(0, 0, 0.01 - 0.0002), Vec3::Zero());
  int touching = 0;
  for (int step = 0; step < 400 && !HasFailure(); ++step) {
    const double scale = step % 2 ? 5e-5 : 5e-6;  // m and rad per step, alternating
    Pose dX = make_pose(scale * Vec3(u(rng), u(rng), 0.2 * u(rng)), scale * Vec3(u(rng), u(rng), u(rng)));
    if (step % 40 == 39) dX.translation().x() += 0.002;
    X_WO = X_WO * dX;
    if (X_WO.translation().x() > 0.01) X_WO.translation().x() -= 0.02;
    // keep it pressed 0.1–0.3 mm into the slab
    X_WO.translation().z() = std::clamp(X_WO.translation().z(), 0.0097, 0.0099);
    touching += same_as_a_fresh_query(*model, *reused, {Pose::Identity(), X_WO}, step);
  }
  EXPECT_GE(touching, 390);  // the comparison is of real contacts, not of empty lists
}

// The same while a cylinder pressed 0.2 mm into the slab slides steadily across it (0.03 mm a
// step) and turns about the vertical (0.02° a step, about its middle): the slab's far corners
// move 4× further than the contact does, so the list is kept by regions near the contact, not
// by the whole slab's motion, and new slab samples keep coming under the cylinder.
TEST(FieldContacts, AReusedQueryFindsWhatAFreshOneFindsWhileAPartSlidesAndTurns) {
  const auto model = slab_and_cylinder(0.008);
  auto reused = model->make_query();
  int touching = 0;
  for (int step = 0; step < 200 && !HasFailure(); ++step) {
    const double y = -0.003 + 0.00003 * step, yaw = 0.02 * std::numbers::pi / 180 * step;
    touching += same_as_a_fresh_query(*model, *reused, {Pose::Identity(), make_pose(Vec3(0.005, y, 0.008 - 0.0002), Vec3(0, 0, yaw))}, step);
  }
  EXPECT_EQ(touching, 200);
}

// find_tracked (sdk/contact.hpp): a pair's points carried with its bodies while they have moved
// less than the tolerance relative to each other, and found afresh beyond it. A 10 mm cube
// pressed 0.1 mm into a slab (and into the ground plane): moved 4 µm further in and 3 µm
// sideways, each point is 4 µm deeper and has moved half the way (it is the midpoint of the
// two surfaces), as a fresh find sees it; lifted clear within the tolerance, its points are
// dropped; moved beyond the tolerance, it gets exactly a fresh query's points.
TEST(FieldContacts, TrackedContactsFollowTheBodiesUntilTheyHaveMovedTheTolerance) {
  const auto cube = cached_solid_field(make_box_mesh(Vec3(0.005, 0.005, 0.005), Pose::Identity()), FieldSettings{});
  for (bool ground : {false, true}) {
    SCOPED_TRACE(ground ? "ground plane" : "slab");
    const auto model = contact_model_for(fixture_and_object(), {ground ? nullptr : slab_field(), cube}, ground);
    auto q = model->make_query();
    const double tol = 1e-5;
    const Pose X0 = make_pose(Vec3(0.001, 0.002, 0.005 - 1e-4), Vec3(0, 0, 0.3));
    std::vector<ContactPoint> at0, moved, fresh;
    q->find_tracked({Pose::Identity(), X0}, true, tol, at0);
    ASSERT_GE(at0.size(), 4u);
    double deepest0 = 0;
    for (const auto& p : at0) deepest0 = std::max(deepest0, p.depth_m);
    EXPECT_NEAR(deepest0 * 1e3, 0.1, 0.005);

    const Vec3 shift(3e-6, 0, -4e-6);
    const Pose X1 = make_pose(X0.translation() + shift, Vec3(0, 0, 0.3));
    q->find_tracked({Pose::Identity(), X1}, true, tol, moved);
    ASSERT_EQ(moved.size(), at0.size());
    for (std::size_t i = 0; i < at0.size(); ++i) {
      EXPECT_NEAR(moved[i].depth_m, at0[i].depth_m + 4e-6, 1e-12) << i;
      EXPECT_LE((moved[i].p_W - (at0[i].p_W + 0.5 * shift)).norm(), 1e-12) << i;
      EXPECT_LE((moved[i].n_W - at0[i].n_W).norm(), 1e-12) << i;
    }
    model->make_query()->find({Pose::Identity(), X1}, true, fresh);
    ASSERT_FALSE(fresh.empty());
    double deepest_tracked = 0, deepest_fresh = 0;
    for (const auto& p : moved) deepest_tracked = std::max(deepest_tracked, p.depth_m);
    for (const auto& p : fresh) deepest_fresh = std::max(deepest_fresh, p.depth_m);
    EXPECT_NEAR(deepest_tracked * 1e3, deepest_fresh * 1e3, 0.001);

    // lifted 0.15 mm within a tolerance of 0.2 mm: every point drawn apart
    auto q2 = model->make_query();
    std::vector<ContactPoint> lifted;
    q2->find_tracked({Pose::Identity(), X0}, true, 2e-4, lifted);
    ASSERT_FALSE(lifted.empty());
    q2->find_tracked({Pose::Identity(), make_pose(X0.translation() + Vec3(0, 0, 1.5e-4), Vec3(0, 0, 0.3))}, true, 2e-4, lifted);
    EXPECT_TRUE(lifted.empty());

    // beyond the tolerance (20 µm sideways and a turn): a fresh find
    const Pose X2 = make_pose(X0.translation() + Vec3(2e-5, 0, 0), Vec3(0, 0, 0.31));
    std::vector<ContactPoint> refreshed;
    q->find_tracked({Pose::Identity(), X2}, true, tol, refreshed);
    model->make_query()->find({Pose::Identity(), X2}, true, fresh);
    expect_same_points(refreshed, fresh, 2);
  }
}

// A query's first find of a pair whose bodies stand exactly where another query of the same
// model first found them is taken from the model (every grasp of a scenario starts with its part
// in the fixture at one pose), and must be what a find computes: the same points, and near
// lists that keep giving a fresh model's points as the part then moves. At a pose a micrometre
// off, the find is computed.
TEST(FieldContacts, AFirstFindTakenFromTheModelIsWhatAFindComputes) {
  const Pose X0 = make_pose(Vec3(0.001, -0.002, 0.008 - 0.0002), Vec3(0, 0, 0.2));
  const auto model = slab_and_cylinder(0.008);
  std::vector<ContactPoint> first;
  model->make_query()->find({Pose::Identity(), X0}, true, first);
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first_finds_taken(*model), 0u);

  auto taken = model->make_query();
  std::vector<ContactPoint> again;
  taken->find({Pose::Identity(), X0}, true, again);
  EXPECT_EQ(first_finds_taken(*model), 1u);
  expect_same_points(again, first, 0);
  // then sliding 0.03 mm and turning 0.02° a step: the copied near lists against a model of
  // its own (whose queries have nothing to take)
  int touching = 0;
  for (int step = 1; step <= 100 && !HasFailure(); ++step) {
    const Pose X = make_pose(X0.translation() + Vec3(0, 3e-5 * step, 0), Vec3(0, 0, 0.2 + 0.02 * std::numbers::pi / 180 * step));
    std::vector<ContactPoint> a, b;
    taken->find({Pose::Identity(), X}, true, a);
    slab_and_cylinder(0.008)->make_query()->find({Pose::Identity(), X}, true, b);
    expect_same_points(a, b, step);
    touching += !a.empty();
  }
  EXPECT_EQ(touching, 100);

  // a micrometre off the first pose: computed, not taken
  const Pose X_off = make_pose(X0.translation() + Vec3(1e-6, 0, -1e-6), Vec3(0, 0, 0.2));
  std::vector<ContactPoint> off, fresh;
  model->make_query()->find({Pose::Identity(), X_off}, true, off);
  EXPECT_EQ(first_finds_taken(*model), 1u);
  slab_and_cylinder(0.008)->make_query()->find({Pose::Identity(), X_off}, true, fresh);
  expect_same_points(off, fresh, -1);
}
