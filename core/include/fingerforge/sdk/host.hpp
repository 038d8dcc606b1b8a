// What core does for a finger generator: the services that need core's machinery (the
// openscad program and its render cache, the ray caster behind the imprint, the exact
// booleans), offered through an interface so that a plugin links nothing of libfingerforge.
// Core passes one in every FingerRequest (sdk/fingers.hpp); its functions are thread-safe, as
// generate() runs on several threads at once.
//
// Part of the plugin SDK (header-only); versioned with the fingers interface.
#pragma once
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "fingerforge/sdk/depth_image.hpp"
#include "fingerforge/sdk/mesh.hpp"

namespace ff {

class FingerHost {
 public:
  virtual ~FingerHost() = default;

  /// Renders an OpenSCAD script with `-D name=expression` for each define (the expressions are
  /// OpenSCAD source: write numbers with scad_number, strings with scad_string) and reads the
  /// result: metres (the script draws in mm), welded. Renders are cached by the content of the
  /// script and the defines. Throws InputError when the output is not a valid mesh, RuntimeError
  /// when openscad fails or runs past timeout_s; both name the script.
  virtual TriMesh render_scad(const std::filesystem::path& script, const std::map<std::string, std::string>& defines,
                              double timeout_s) const = 0;

  /// The layered depth image of a closed mesh on a grid of columns along z (sdk/depth_image.hpp):
  /// per column, the sorted intervals inside the solid (winding number > 0).
  virtual DepthImage layered_depth_image(const TriMesh& mesh, const ColumnGrid& grid) const = 0;

  /// The exact intersection of two closed solids (CGAL corefinement), cleaned of slivers;
  /// `what` names the result in the InvalidDesign (sdk/fingers.hpp) thrown when an input is not a
  /// closed solid or the result would not be a 2-manifold one.
  virtual TriMesh intersect_solids(const TriMesh& a, const TriMesh& b, const std::string& what) const = 0;
};

/// A number as an OpenSCAD literal that reads back to the same double.
inline std::string scad_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// A string as an OpenSCAD string literal.
inline std::string scad_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace ff
