// Mesh analyses: topology checks, volume, centroid and inertia against closed forms.
#include <gtest/gtest.h>

#include <numbers>

#include "fingerforge/sdk/error.hpp"
#include "fingerforge/mesh.hpp"

using namespace ff;

TEST(Mesh, BoxIsClosedOutwardWithExactMassProperties) {
  const Vec3 h(0.01, 0.02, 0.03);
  const TriMesh m = make_box_mesh(h, make_pose(Vec3(1, 2, 3), Vec3(0, 0, 0)));
  const MeshTopology t = analyze_topology(m);
  EXPECT_TRUE(t.closed());
  EXPECT_TRUE(t.consistently_oriented());
  EXPECT_EQ(t.edges, 18u);
  EXPECT_NEAR(signed_volume(m), 8 * h.prod(), 1e-15);
  EXPECT_NEAR(surface_area(m), 8 * (h.x() * h.y() + h.y() * h.z() + h.x() * h.z()), 1e-12);
  const double mass = 2.0;
  const MassProperties mp = mass_properties(m, mass);
  EXPECT_NEAR((mp.p_com - Vec3(1, 2, 3)).norm(), 0, 1e-9);
  // solid box: I_xx = m (b² + c²) / 12 with full side lengths
  const Vec3 s = 2 * h;
  EXPECT_NEAR(mp.I_com(0, 0), mass * (s.y() * s.y() + s.z() * s.z()) / 12, 1e-9);
  EXPECT_NEAR(mp.I_com(1, 1), mass * (s.x() * s.x() + s.z() * s.z()) / 12, 1e-9);
  EXPECT_NEAR(mp.I_com(2, 2), mass * (s.x() * s.x() + s.y() * s.y()) / 12, 1e-9);
  EXPECT_NEAR(mp.I_com(0, 1), 0, 1e-9);
}

TEST(Mesh, CylinderVolumeApproachesPiR2H) {
  const TriMesh m = make_cylinder_mesh(0.005, 0.05, 256);
  EXPECT_TRUE(analyze_topology(m).closed());
  EXPECT_NEAR(signed_volume(m), std::numbers::pi * 25e-6 * 0.05, 1e-3 * std::numbers::pi * 25e-6 * 0.05);
  const MassProperties mp = mass_properties(m, 1.0);
  EXPECT_NEAR(mp.I_com(2, 2), 0.5 * 1.0 * 25e-6, 1e-3 * 0.5 * 25e-6);
}

TEST(Mesh, OpenMeshReportsOpenEdgesAndIsRefusedAsSolid) {
  TriMesh m = make_box_mesh(Vec3(1, 1, 1));
  m.triangles.pop_back();
  const MeshTopology t = analyze_topology(m);
  EXPECT_FALSE(t.closed());
  EXPECT_EQ(t.open_edges, 3u);
  try {
    require_solid(m, "object");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("3 open edges"), std::string::npos) << e.what();
  }
}

TEST(Mesh, FlippedTriangleIsInconsistentOrientation) {
  TriMesh m = make_box_mesh(Vec3(1, 1, 1));
  std::swap(m.triangles[0][1], m.triangles[0][2]);
  const MeshTopology t = analyze_topology(m);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.misoriented_edges, 3u);
  EXPECT_THROW(require_solid(m, "object"), InputError);
}

TEST(Mesh, InwardNormalsRefused) {
  TriMesh m = make_box_mesh(Vec3(1, 1, 1));
  flip(m);
  EXPECT_LT(signed_volume(m), 0);
  EXPECT_THROW(require_solid(m, "object"), InputError);
}

TEST(Mesh, NonManifoldEdgeCounted) {
  TriMesh a = make_box_mesh(Vec3(1, 1, 1));
  TriMesh b = make_box_mesh(Vec3(1, 1, 1), make_pose(Vec3(2, 0, 0), Vec3::Zero()));
  append(a, b);
  weld(a);  // the boxes share an edge-free face: welding makes 4 edges used 4 times
  EXPECT_GT(analyze_topology(a).non_manifold_edges, 0u);
}

TEST(Mesh, WeldMergesDuplicatesAndDropsDegenerates) {
  TriMesh m;
  m.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 0, 0), Vec3(0, 0, 0)};
  m.triangles = {{0, 1, 2}, {3, 4, 3}};
  EXPECT_EQ(weld(m), 1u);
  EXPECT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(m.triangles.size(), 1u);
}
