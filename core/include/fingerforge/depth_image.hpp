// A layered depth image of a closed mesh: on a regular grid of columns parallel to z, the
// z-values where each column's centre line crosses the surface. Consecutive pairs of crossings
// bound the intervals where the column is inside the solid. Used by the convex-part
// decomposition (collision.hpp) and by the imprint method (IFM), which needs exactly the
// per-column inside intervals of the object seen along the closing direction.
#pragma once
#include "fingerforge/mesh.hpp"
#include "fingerforge/sdk/depth_image.hpp"

namespace ff {

/// Casts every column of the grid against the mesh (already in the frame whose z is the
/// viewing direction; outward normals). Inside is where the winding number of the crossings
/// is positive, so a column through a shared edge or vertex counts it once; an interval left
/// open at the end (an open mesh) is dropped. O(triangles × columns each covers).
DepthImage layered_depth_image(const TriMesh& mesh, const ColumnGrid& grid);

}  // namespace ff
