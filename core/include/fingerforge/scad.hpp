// OpenSCAD rendering: a .scad script plus `-D name=value` definitions → STL, run headless
// through the `openscad` CLI with a time bound, cached by a hash of script, definitions and
// the OpenSCAD version.
#pragma once
#include <filesystem>
#include <map>
#include <string>

#include "fingerforge/sdk/host.hpp"  // scad_number, scad_string

namespace ff {

/// Folder of the render cache: $FINGERFORGE_CACHE, else $XDG_CACHE_HOME/fingerforge, else ~/.cache/fingerforge.
std::filesystem::path cache_dir();

/// Renders the script and returns the path of the cached STL. Errors (openscad missing,
/// failing, hanging past timeout_s, writing no STL) are RuntimeErrors naming the script and
/// quoting openscad's stderr.
std::filesystem::path render_scad(const std::filesystem::path& script, const std::map<std::string, double>& defines,
                                  double timeout_s = 120.0);

/// The same with each definition given as an OpenSCAD expression (a number, or a string made
/// with scad_string, sdk/host.hpp), e.g. {"finger", scad_string("left")}.
std::filesystem::path render_scad_expr(const std::filesystem::path& script, const std::map<std::string, std::string>& defines,
                                       double timeout_s = 120.0);

/// "OpenSCAD version 2021.01" or throws when openscad is not installed.
const std::string& openscad_version();

}  // namespace ff
