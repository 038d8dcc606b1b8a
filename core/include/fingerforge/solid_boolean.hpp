// Boolean operations on closed solids (exact, CGAL corefinement on EPECK coordinates): what a
// finger generator uses to combine a drawn body with a computed cut, e.g. an imprint cut into a
// PFO finger (plugins/fingers/pfo-ifm). Inputs and output are closed, outward-oriented meshes
// in one frame (metres); the output is welded.
#pragma once
#include <string>

#include "fingerforge/mesh.hpp"

namespace ff {

/// The material common to both solids. Throws InvalidDesign naming `what` when an input is not
/// a closed solid or the result would not be a 2-manifold solid. Generators reach it through
/// FingerHost::intersect_solids (sdk/host.hpp).
TriMesh intersect_solids(const TriMesh& a, const TriMesh& b, const std::string& what);

}  // namespace ff
