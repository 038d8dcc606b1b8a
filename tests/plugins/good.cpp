// A valid (if useless) optimizer plugin: the registry must accept it.
#include "fingerforge/sdk/optimizer.hpp"

namespace {
struct Nothing {};
const char* const kCaps[] = {"test", nullptr};
}  // namespace
FINGERFORGE_PLUGIN(FF_PLUGIN_OPTIMIZER, "test-good", "1.0", "a valid test plugin", Nothing, kCaps)
