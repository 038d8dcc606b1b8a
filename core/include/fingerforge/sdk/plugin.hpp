// The plugin boundary (C++17) and the plugin SDK.
//
// The SDK is the folder this header is in, fingerforge/sdk/: the only headers a plugin
// includes, all header-only, so a plugin links nothing of libfingerforge (core is a static
// library of the fingerforge program; the one thing a plugin needs of core at run time, finger
// generators' services, comes through the FingerHost interface, sdk/host.hpp). Installed with
// `cmake --install` and found with `find_package(fingerforge)`, target fingerforge::sdk
// (docs/plugins.md, "Building a plugin out of tree").
//
// A plugin is a shared object that exports one C function, `fingerforge_plugin`, returning a
// pointer to a static descriptor. The loader checks, before trusting anything else in it:
//   1. api_version == FINGERFORGE_PLUGIN_API_VERSION: the layout of the descriptor itself;
//   2. descriptor_size == sizeof(ff_plugin_descriptor);
//   3. interface_version == the version of the kind's interface this fingerforge was built
//      with (FF_SDK_ENGINE_VERSION, FF_SDK_FINGERS_VERSION, FF_SDK_OPTIMIZER_VERSION): what
//      crosses the boundary is C++ (vtables, std containers, Eigen values, the Scenario), so a
//      plugin built against another version of its interface would call through a stale vtable
//      or misread a struct. It is refused instead, with both versions named.
// tests/unit/sdk_digest_test.cpp holds a digest of each interface's headers beside its version:
// changing a header without raising the version fails it.
//
// The factory returns an object of the interface that belongs to the kind:
//   engine    → ff::Engine*          (fingerforge/sdk/engine.hpp)
//   fingers   → ff::FingerGenerator* (fingerforge/sdk/fingers.hpp)
//   optimizer → ff::Optimizer*       (fingerforge/sdk/optimizer.hpp)
// and `destroy` deletes it, so memory never crosses allocators.
#pragma once
#include <cstdint>

// 2: FingerPair carries the pose a pair was made to hold the object in (closed_travel_m).
// 3: ContactQuery::find_tracked (contacts carried with the bodies between refreshes).
// 4: the descriptor carries the version of its kind's interface and the plugin's aliases; the
//    interfaces are versioned one by one from here on (FF_SDK_*_VERSION).
#define FINGERFORGE_PLUGIN_API_VERSION 4u
#define FINGERFORGE_PLUGIN_ENTRY_NAME "fingerforge_plugin"

extern "C" {

enum ff_plugin_kind : std::int32_t { FF_PLUGIN_ENGINE = 1, FF_PLUGIN_FINGERS = 2, FF_PLUGIN_OPTIMIZER = 3 };

struct ff_plugin_descriptor {
  std::uint32_t api_version;        ///< FINGERFORGE_PLUGIN_API_VERSION the plugin was built with
  std::uint32_t descriptor_size;    ///< sizeof(ff_plugin_descriptor) the plugin was built with
  std::int32_t kind;                ///< ff_plugin_kind
  std::uint32_t interface_version;  ///< FF_SDK_<KIND>_VERSION the plugin was built with
  const char* name;                 ///< unique within its kind, e.g. "ode"
  const char* version;              ///< the plugin's own version, e.g. "0.1.0"
  const char* description;          ///< one line
  const char* const* capabilities;  ///< null-terminated list, e.g. {"kinematic-base", nullptr}
  const char* const* aliases;       ///< null-terminated list of other names, e.g. {"pfo", nullptr}; may be null
  void* (*create)();                ///< a new instance of the kind's interface
  void (*destroy)(void*);           ///< deletes what create returned
};

typedef const ff_plugin_descriptor* (*ff_plugin_entry_fn)();
}

namespace ff {
/// The version of the interface of plugin kind K, defined by the kind's interface header
/// (sdk/engine.hpp, sdk/fingers.hpp, sdk/optimizer.hpp): a plugin that does not include its
/// kind's interface does not compile.
template <int K>
struct InterfaceVersion;
}  // namespace ff

/// Defines the entry point of a plugin whose interface implementation is `Impl`; CAPS and
/// ALIASES name null-terminated `const char* const[]` lists (ALIASES may be nullptr).
#define FINGERFORGE_PLUGIN_WITH_ALIASES(KIND, NAME, VERSION, DESCRIPTION, Impl, CAPS, ALIASES)          \
  namespace {                                                                                         \
  void* ff_plugin_create_() { return new Impl(); }                                                    \
  void ff_plugin_destroy_(void* p) { delete static_cast<Impl*>(p); }                                  \
  const ff_plugin_descriptor ff_plugin_descriptor_ = {FINGERFORGE_PLUGIN_API_VERSION,                 \
                                                      sizeof(ff_plugin_descriptor),                   \
                                                      KIND,                                           \
                                                      ::ff::InterfaceVersion<KIND>::value,            \
                                                      NAME,                                           \
                                                      VERSION,                                        \
                                                      DESCRIPTION,                                    \
                                                      CAPS,                                           \
                                                      ALIASES,                                        \
                                                      &ff_plugin_create_,                             \
                                                      &ff_plugin_destroy_};                           \
  }                                                                                                   \
  extern "C" __attribute__((visibility("default"))) const ff_plugin_descriptor* fingerforge_plugin() { \
    return &ff_plugin_descriptor_;                                                                    \
  }

/// The same without aliases.
#define FINGERFORGE_PLUGIN(KIND, NAME, VERSION, DESCRIPTION, Impl, CAPS) \
  FINGERFORGE_PLUGIN_WITH_ALIASES(KIND, NAME, VERSION, DESCRIPTION, Impl, CAPS, nullptr)
