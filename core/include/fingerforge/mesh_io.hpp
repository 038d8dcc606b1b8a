// Mesh files. STL (binary and ASCII) and OBJ are read with full validation: every malformed
// file is an InputError naming the file, what is wrong and, for text formats, the line.
// File coordinates are millimetres; meshes in memory are metres.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "fingerforge/mesh.hpp"

namespace ff {

enum class MeshFormat { StlBinary, StlAscii, Obj };
const char* to_string(MeshFormat f);

struct MeshFile {
  TriMesh mesh;  ///< metres, welded
  MeshFormat format = MeshFormat::StlBinary;
  std::size_t triangles_in_file = 0;
  std::size_t degenerate_dropped = 0;
};

/// Parses mesh bytes; `name` is used in messages. The format is detected from the content
/// (a binary STL whose header starts with "solid" is still binary when its size says so).
MeshFile parse_mesh(std::string_view bytes, const std::string& name, bool obj_hint = false);
/// Reads a mesh file (.stl or .obj).
MeshFile read_mesh(const std::filesystem::path& path);

/// Writes a binary STL in millimetres, through a temporary file renamed into place.
void write_stl(const std::filesystem::path& path, const TriMesh& mesh, const std::string& header = "fingerforge");

/// Whether this process writes outputs (default: yes). In a run where several processes compute
/// the same thing (MPI ranks, see docs/performance.md) only one writes; the others turn this
/// off and every output function here (and the design journal) then does nothing.
bool writes_outputs();
void set_writes_outputs(bool on);

/// Writes `content` to `path` atomically: temp file in the same folder, flush, rename.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);
/// Reads a whole file; InputError naming it if it cannot be opened.
std::string read_file(const std::filesystem::path& path);
/// Why `path` is no regular file to read: "" if it is one, "does not exist", or "cannot be
/// looked up (the system's reason)" for a name the system refuses (too long, a loop of links,
/// no permission). Never throws, where std::filesystem::is_regular_file(path) would.
std::string regular_file_problem(const std::filesystem::path& path);

}  // namespace ff
