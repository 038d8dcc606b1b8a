// A finger as a two-sided height field over its footprint in the (y, z) plane of the finger
// frame: at every node the finger's material spans x ∈ [back, front]. Block and round base
// shapes are exactly this (a round finger's front and back meet at its rim), and so is any
// base shape with an imprint cut from the front and the stroke's sweep cut from the back.
// Meshing it gives a closed, consistently oriented solid by construction.
//
// A finger drawn by a script (the PFO body of pfo-ifm) is sampled the same way, on a footprint
// one node larger than its outline: nodes where no material lies are *empty* and take no part
// in an imprint; such a field describes where to cut, and the finger itself stays the
// script's mesh (see height_field_of_mesh).
#pragma once
#include <vector>

#include "fingerforge/sdk/depth_image.hpp"
#include "fingerforge/sdk/host.hpp"
#include "fingerforge/sdk/mesh.hpp"
#include "fingerforge/sdk/scenario.hpp"

namespace ff::ifm {

struct HeightFieldSolid {
  int ny = 0, nz = 0;       ///< nodes across (y) and along (z) the finger
  double y0 = 0, z0 = 0;    ///< position of node (0, 0), m
  double dy = 0, dz = 0;    ///< node spacing, m
  std::vector<double> front, back;  ///< x of the material's front and back faces per node, m
  /// Per node: material lies on it. Empty (the usual case): every node has. An empty node's
  /// front and back are those of the nearest node with material, so that the imprint tells
  /// what is in front of the finger from what is behind it there as at the finger's edge.
  std::vector<char> material;

  double y(int j) const { return y0 + dy * j; }
  double z(int k) const { return z0 + dz * k; }
  int index(int j, int k) const { return k * ny + j; }
  bool on_rim(int j, int k) const { return j == 0 || k == 0 || j == ny - 1 || k == nz - 1; }
  /// No material at node n (only in fields sampled from a mesh).
  bool empty(int n) const { return !material.empty() && !material[n]; }
};

/// The base shape sampled at (at most) `cell_m` spacing: a block is flat front and back; a
/// round finger (axis along z, touching x = 0) has front and back on its circle.
HeightFieldSolid base_height_field(const FingerShape& shape, double cell_m);

/// A mesh in the finger frame seen along x_F, one column per node of `h` and `margin` more
/// nodes on every side: image x = y_F, image y = z_F, depth = x_F.
DepthImage columns_along_x(const FingerHost& host, const TriMesh& mesh_F, const HeightFieldSolid& h, int margin);

/// A closed finger mesh (finger frame) sampled along x_F at `cell_m` spacing over its (y, z)
/// outline, with a node beyond it on every side: per node the extent [back, front] of the
/// material on that line (a line that crosses the solid more than once spans all of it), or
/// empty where the line misses it. Throws InvalidDesign when no line meets the mesh.
HeightFieldSolid height_field_of_mesh(const FingerHost& host, const TriMesh& finger_F, double cell_m);

/// The closed triangle mesh of the solid (no empty nodes), in the finger frame (m). Rim nodes where front and
/// back coincide share one vertex, so a round finger's sides close without slivers.
TriMesh mesh_height_field_solid(const HeightFieldSolid& h);

}  // namespace ff::ifm
