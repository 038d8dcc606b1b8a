// A plugin built against a future API version: the registry must refuse it by name.
#include "fingerforge/sdk/plugin.hpp"

namespace {
const char* const kCaps[] = {nullptr};
void* create() { return nullptr; }
void destroy(void*) {}
const ff_plugin_descriptor kDesc = {999u,    sizeof(ff_plugin_descriptor), FF_PLUGIN_ENGINE, 1u, "future", "9",
                                    "built against API 999", kCaps, nullptr, &create, &destroy};
}  // namespace
extern "C" __attribute__((visibility("default"))) const ff_plugin_descriptor* fingerforge_plugin() { return &kDesc; }
