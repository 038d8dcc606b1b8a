// The plugin boundary (C++17). A plugin is a shared object that exports one C function,
// `fingerforge_plugin`, returning a pointer to a static descriptor. The loader checks the API
// version and the descriptor's size before reading anything else from it, so a plugin built
// against another version of this header is refused instead of misread.
//
// The factory returns an object of the interface that belongs to the kind:
//   engine    → ff::Engine*          (fingerforge/engine_api.hpp)
//   fingers   → ff::FingerGenerator* (fingerforge/fingers_api.hpp)
//   optimizer → ff::Optimizer*       (fingerforge/optimizer_api.hpp)
// and `destroy` deletes it, so memory never crosses allocators.
#pragma once
#include <cstdint>

// 2: FingerPair carries the pose a pair was made to hold the object in (closed_travel_m).
// 3: ContactQuery::find_tracked (contacts carried with the bodies between refreshes).
#define FINGERFORGE_PLUGIN_API_VERSION 3u
#define FINGERFORGE_PLUGIN_ENTRY_NAME "fingerforge_plugin"

extern "C" {

enum ff_plugin_kind : std::int32_t { FF_PLUGIN_ENGINE = 1, FF_PLUGIN_FINGERS = 2, FF_PLUGIN_OPTIMIZER = 3 };

struct ff_plugin_descriptor {
  std::uint32_t api_version;      ///< FINGERFORGE_PLUGIN_API_VERSION the plugin was built with
  std::uint32_t descriptor_size;  ///< sizeof(ff_plugin_descriptor) the plugin was built with
  std::int32_t kind;              ///< ff_plugin_kind
  const char* name;               ///< unique within its kind, e.g. "ode"
  const char* version;            ///< the plugin's own version, e.g. "0.1.0"
  const char* description;        ///< one line
  const char* const* capabilities;  ///< null-terminated list, e.g. {"box-parts", "stiction", nullptr}
  void* (*create)();              ///< a new instance of the kind's interface
  void (*destroy)(void*);         ///< deletes what create returned
};

typedef const ff_plugin_descriptor* (*ff_plugin_entry_fn)();
}

/// Defines the entry point of a plugin whose interface implementation is `Impl`; CAPS names a
/// null-terminated `const char* const[]` of capability strings.
#define FINGERFORGE_PLUGIN(KIND, NAME, VERSION, DESCRIPTION, Impl, CAPS)                             \
  namespace {                                                                                         \
  void* ff_plugin_create_() { return new Impl(); }                                                    \
  void ff_plugin_destroy_(void* p) { delete static_cast<Impl*>(p); }                                  \
  const ff_plugin_descriptor ff_plugin_descriptor_ = {FINGERFORGE_PLUGIN_API_VERSION,                 \
                                                      sizeof(ff_plugin_descriptor),                   \
                                                      KIND,                                           \
                                                      NAME,                                           \
                                                      VERSION,                                        \
                                                      DESCRIPTION,                                    \
                                                      CAPS,                                           \
                                                      &ff_plugin_create_,                             \
                                                      &ff_plugin_destroy_};                           \
  }                                                                                                   \
  extern "C" __attribute__((visibility("default"))) const ff_plugin_descriptor* fingerforge_plugin() { \
    return &ff_plugin_descriptor_;                                                                    \
  }
