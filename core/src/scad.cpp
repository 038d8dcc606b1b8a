#include "fingerforge/scad.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <sstream>

#include "fingerforge/content_hash.hpp"
#include "fingerforge/sdk/error.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/process.hpp"

namespace ff {

std::filesystem::path cache_dir() {
  if (const char* d = std::getenv("FINGERFORGE_CACHE"); d && *d) return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) return std::filesystem::path(d) / "fingerforge";
  if (const char* d = std::getenv("HOME"); d && *d) return std::filesystem::path(d) / ".cache" / "fingerforge";
  return std::filesystem::temp_directory_path() / "fingerforge-cache";
}

const std::string& openscad_version() {
  static std::once_flag once;
  static std::string version;
  std::call_once(once, [] {
    const ProcessResult r = run_process({"openscad", "--version"}, 30);
    std::string v = r.err + r.out;
    while (!v.empty() && std::isspace(static_cast<unsigned char>(v.back()))) v.pop_back();
    if (r.exit_code == 0) version = v;
  });
  if (version.empty()) throw RuntimeError("openscad is not installed or does not run; install the Debian package 'openscad'");
  return version;
}

std::filesystem::path render_scad(const std::filesystem::path& script, const std::map<std::string, double>& numbers,
                                  double timeout_s) {
  std::map<std::string, std::string> defines;
  for (const auto& [k, v] : numbers) defines[k] = scad_number(v);
  return render_scad_expr(script, defines, timeout_s);
}

std::filesystem::path render_scad_expr(const std::filesystem::path& script, const std::map<std::string, std::string>& defines,
                                       double timeout_s) {
  const std::string text = read_file(script);
  std::ostringstream key;
  key << openscad_version() << '\n' << text << '\n';
  for (const auto& [k, v] : defines) key << k << '=' << v << '\n';
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(fnv1a_64(key.str())));
  const std::filesystem::path dir = cache_dir() / "scad";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw RuntimeError(dir.string() + ": cannot create the render cache (" + ec.message() + ")");
  const std::filesystem::path out = dir / (script.stem().string() + "-" + hash + ".stl");
  if (std::filesystem::exists(out)) return out;

  // Render to a private temp name, then rename: concurrent renders of the same key never see
  // a half-written STL.
  const std::filesystem::path tmp = dir / (std::string(hash) + ".tmp" + std::to_string(::getpid()) + ".stl");
  std::vector<std::string> argv{"openscad", "-o", tmp.string()};
  for (const auto& [k, v] : defines) {
    argv.push_back("-D");
    argv.push_back(k + "=" + v);
  }
  argv.push_back(std::filesystem::absolute(script).string());
  const ProcessResult r = run_process(argv, timeout_s);
  auto tail = [](const std::string& s) { return s.size() > 2000 ? "…" + s.substr(s.size() - 2000) : s; };
  if (r.timed_out) {
    std::filesystem::remove(tmp, ec);
    throw RuntimeError(script.string() + ": openscad did not finish within " + scad_number(timeout_s) +
                       " s and was stopped; stderr:\n" + tail(r.err));
  }
  if (r.exit_code != 0 || !std::filesystem::exists(tmp) || std::filesystem::file_size(tmp, ec) == 0) {
    std::filesystem::remove(tmp, ec);
    throw RuntimeError(script.string() + ": openscad failed (exit " + std::to_string(r.exit_code) + "); stderr:\n" +
                       tail(r.err));
  }
  std::filesystem::rename(tmp, out, ec);
  if (ec) throw RuntimeError(out.string() + ": cannot store the render (" + ec.message() + ")");
  return out;
}

}  // namespace ff
