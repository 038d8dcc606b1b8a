// libFuzzer target: the mesh reader (binary and ASCII STL, OBJ). Every input must either parse
// into a mesh whose indices are in range, or be refused with an InputError; anything else
// (a crash, a sanitizer report, another exception) is a bug.
#include <cstdint>
#include <string_view>

#include "fingerforge/sdk/error.hpp"
#include "fingerforge/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  for (bool obj : {false, true}) {
    try {
      const ff::MeshFile m = ff::parse_mesh(bytes, "fuzz-input", obj);
      for (const auto& t : m.mesh.triangles)
        for (int i : t)
          if (i < 0 || static_cast<std::size_t>(i) >= m.mesh.vertices.size()) __builtin_trap();
      (void)ff::analyze_topology(m.mesh);
    } catch (const ff::InputError&) {
    }
  }
  return 0;
}
