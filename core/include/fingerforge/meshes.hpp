// Loading the solids a scenario names: STL/OBJ read directly, .scad rendered through
// openscad first (cached). Every one must be a closed, consistently oriented solid.
#pragma once
#include <filesystem>
#include <string>

#include "fingerforge/mesh.hpp"

namespace ff {

/// Reads (or renders and reads) a solid; `what` names its role in messages ("object", "fixture").
TriMesh load_solid(const std::filesystem::path& file, const std::string& what);

}  // namespace ff
