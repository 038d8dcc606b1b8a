// An engine plugin with the descriptor of this fingerforge but built against another version of
// the engine interface (its vtable or its structs may differ): the registry must refuse it,
// naming the interface and both versions.
#include "fingerforge/sdk/engine.hpp"

namespace {
const char* const kCaps[] = {nullptr};
void* create() { return nullptr; }
void destroy(void*) {}
const ff_plugin_descriptor kDesc = {FINGERFORGE_PLUGIN_API_VERSION,
                                    sizeof(ff_plugin_descriptor),
                                    FF_PLUGIN_ENGINE,
                                    FF_SDK_ENGINE_VERSION + 1,
                                    "stale-engine",
                                    "1",
                                    "built against the next engine interface",
                                    kCaps,
                                    nullptr,
                                    &create,
                                    &destroy};
}  // namespace
extern "C" __attribute__((visibility("default"))) const ff_plugin_descriptor* fingerforge_plugin() { return &kDesc; }
