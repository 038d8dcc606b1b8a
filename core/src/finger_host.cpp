#include "fingerforge/finger_host.hpp"

#include "fingerforge/depth_image.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/scad.hpp"
#include "fingerforge/solid_boolean.hpp"

namespace ff {
namespace {

class CoreFingerHost final : public FingerHost {
 public:
  TriMesh render_scad(const std::filesystem::path& script, const std::map<std::string, std::string>& defines,
                      double timeout_s) const override {
    return read_mesh(render_scad_expr(script, defines, timeout_s)).mesh;
  }
  DepthImage layered_depth_image(const TriMesh& mesh, const ColumnGrid& grid) const override {
    return ff::layered_depth_image(mesh, grid);
  }
  TriMesh intersect_solids(const TriMesh& a, const TriMesh& b, const std::string& what) const override {
    return ff::intersect_solids(a, b, what);
  }
};

}  // namespace

const FingerHost& core_finger_host() {
  static const CoreFingerHost host;
  return host;
}

}  // namespace ff
