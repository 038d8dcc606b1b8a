#include "fingerforge/engine_features.hpp"

#include "fingerforge/sdk/error.hpp"

namespace ff {

void require_engine_features(const PluginInfo& engine, const std::vector<std::string>& needed, const std::string& needed_by) {
  for (const std::string& f : needed) {
    if (engine.has(f)) continue;
    std::string has;
    for (const std::string& c : engine.capabilities) has += (has.empty() ? "" : ", ") + c;
    throw InputError("engine '" + engine.name + "' (" + engine.path.string() + ") does not have the feature '" + f +
                     "', which " + needed_by + " needs; it has: " + (has.empty() ? "(none)" : has));
  }
}

}  // namespace ff
