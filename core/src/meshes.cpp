#include "fingerforge/meshes.hpp"

#include "fingerforge/mesh_io.hpp"
#include "fingerforge/scad.hpp"

namespace ff {

TriMesh load_solid(const std::filesystem::path& file, const std::string& what) {
  std::filesystem::path stl = file;
  if (file.extension() == ".scad") stl = render_scad(file, {});
  MeshFile mf = read_mesh(stl);
  require_solid(mf.mesh, what + " mesh " + file.string());
  return std::move(mf.mesh);
}

}  // namespace ff
