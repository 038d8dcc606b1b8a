#include "common.hpp"

#include "fingerforge/sdk/error.hpp"
#include "fingerforge/units.hpp"

namespace ff::cli {

Verbosity g_verbosity = Verbosity::Normal;
std::string g_program = "fingerforge";
std::string g_command_line;

void log(const std::string& line) {
  if (g_verbosity != Verbosity::Quiet) std::cerr << line << '\n';
}
void debug(const std::string& line) {
  if (g_verbosity == Verbosity::Verbose) std::cerr << line << '\n';
}

int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << g_program << ": error: " << e.what() << '\n';
    return kExitInput;
  } catch (const std::exception& e) {
    std::cerr << g_program << ": error: " << e.what() << '\n';
    return kExitRuntime;
  }
}

nlohmann::json mm3(const Vec3& p) { return {p.x() * units::kMToMm, p.y() * units::kMToMm, p.z() * units::kMToMm}; }

nlohmann::json pose_json(const Pose& X) {
  const Vec3 rpy = rpy_from_rotation(X.linear()) * units::kRadToDeg;
  return {{"xyz_mm", mm3(X.translation())}, {"rpy_deg", {rpy.x(), rpy.y(), rpy.z()}}};
}

}  // namespace ff::cli
