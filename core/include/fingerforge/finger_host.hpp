// Core's side of the FingerHost interface (sdk/host.hpp): the services finger generators call,
// implemented with core's openscad runner, ray caster and exact booleans. One instance for the
// process; it holds no state of its own (the render cache is on disk), so it is thread-safe.
#pragma once
#include "fingerforge/sdk/host.hpp"

namespace ff {

const FingerHost& core_finger_host();

}  // namespace ff
