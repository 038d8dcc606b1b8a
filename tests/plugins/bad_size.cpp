// A plugin whose descriptor layout differs (an older header with fewer fields).
#include <cstdint>

#include "fingerforge/sdk/plugin.hpp"

namespace {
struct OldDescriptor {
  std::uint32_t api_version, descriptor_size;
  std::int32_t kind;
  const char* name;
};
const OldDescriptor kDesc = {FINGERFORGE_PLUGIN_API_VERSION, sizeof(OldDescriptor), FF_PLUGIN_ENGINE, "old"};
}  // namespace
extern "C" __attribute__((visibility("default"))) const void* fingerforge_plugin() { return &kDesc; }
