#include "fingerforge/solid_boolean.hpp"

#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>

#include <cmath>
#include <numbers>

#include "cgal_mesh.hpp"
#include "fingerforge/sdk/fingers.hpp"

namespace ff {

TriMesh intersect_solids(const TriMesh& a, const TriMesh& b, const std::string& what) {
  cgal::Mesh ma = cgal::to_cgal(a), mb = cgal::to_cgal(b);
  if (!CGAL::is_closed(ma) || !CGAL::is_closed(mb)) throw InvalidDesign(what + ": an input is not a closed solid");
  cgal::Mesh out;
  if (!CGAL::Polygon_mesh_processing::corefine_and_compute_intersection(ma, mb, out))
    throw InvalidDesign(what + ": the intersection would not give a 2-manifold solid");
  // Corefinement leaves slivers where the two surfaces cross near each other's vertices: exact,
  // but once rounded to doubles they have no area, and a slicer sees a hole. Collapse every edge
  // shorter than 20 µm (a fifth of a fine printer's layer; the slivers measured were 1–20 µm
  // across) and flip near-flat caps (an angle above 179.9°; flipping a fatter one on a curved
  // face would move the surface).
  namespace PMP = CGAL::Polygon_mesh_processing;
  PMP::experimental::remove_almost_degenerate_faces(out, std::cos(179.9 * std::numbers::pi / 180), 1.0, 2e-5);
  TriMesh m = cgal::from_cgal(out);
  weld(m);
  return m;
}

}  // namespace ff
