// The plugin registry: finds plugin shared objects, checks their handshake, and creates
// instances by kind and name. A plugin that fails any check is refused with the reason and the
// others still load.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fingerforge/sdk/plugin.hpp"

namespace ff {

enum class PluginKind { Engine = FF_PLUGIN_ENGINE, Fingers = FF_PLUGIN_FINGERS, Optimizer = FF_PLUGIN_OPTIMIZER };
const char* to_string(PluginKind k);
/// The version of the kind's interface this fingerforge was built with (FF_SDK_<KIND>_VERSION).
std::uint32_t interface_version(PluginKind k);

struct PluginInfo {
  PluginKind kind;
  std::string name, version, description;
  std::vector<std::string> capabilities;
  std::vector<std::string> aliases;  ///< other names the plugin answers to (e.g. "pfo"), declared by it
  std::filesystem::path path;
  const ff_plugin_descriptor* descriptor = nullptr;
  bool has(const std::string& capability) const;
};

struct PluginRefusal {
  std::filesystem::path path;
  std::string reason;
  /// The name and kind the plugin declares, when its descriptor has this fingerforge's layout
  /// (API version and size match) so that they can be read; empty and 0 otherwise.
  std::string name;
  int kind = 0;
};

class Engine;
class FingerGenerator;
class Optimizer;

/// The kind of plugin that implements interface T: a plugin is only ever created as the
/// interface of its own kind (no other T compiles), so a fingers plugin can never be cast to an
/// Engine. The interfaces: sdk/engine.hpp, sdk/fingers.hpp, sdk/optimizer.hpp.
template <class T>
struct PluginInterface;  // undefined: T is not a plugin interface
template <>
struct PluginInterface<Engine> {
  static constexpr PluginKind kind = PluginKind::Engine;
};
template <>
struct PluginInterface<FingerGenerator> {
  static constexpr PluginKind kind = PluginKind::Fingers;
};
template <>
struct PluginInterface<Optimizer> {
  static constexpr PluginKind kind = PluginKind::Optimizer;
};

/// An instance created by a plugin, destroyed by the same plugin.
template <class T>
using PluginPtr = std::unique_ptr<T, void (*)(void*)>;

class Registry {
 public:
  Registry() = default;
  ~Registry();
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  /// Build tree's plugin folder, the install prefix's, then each entry of FINGERFORGE_PLUGIN_PATH.
  static std::vector<std::filesystem::path> default_search_path();
  /// The registry of the default search path, loaded once per process.
  static Registry& global();

  /// Loads every `*.so` in each folder (non-existent folders are skipped), in name order.
  void scan(const std::vector<std::filesystem::path>& folders);
  /// Loads one file; returns false and records a refusal when it is not a valid plugin.
  bool load(const std::filesystem::path& file);

  const std::vector<PluginInfo>& plugins() const { return plugins_; }
  const std::vector<PluginRefusal>& refusals() const { return refusals_; }
  /// The plugin of that kind whose name or one of whose aliases is `name`.
  const PluginInfo* find(PluginKind kind, const std::string& name) const;
  /// Like find, but an InputError listing the known names of that kind when there is none.
  const PluginInfo& require(PluginKind kind, const std::string& name) const;
  std::vector<std::string> names(PluginKind kind) const;
  /// The plugins of a kind with their aliases, as error messages list them:
  /// "ifm-imprint (also ifm), pfo-ifm, pfo-openscad (also pfo)"; empty when none was found.
  std::string known_names(PluginKind kind) const;

  /// Creates an instance of the plugin of T's kind with that name (an InputError listing the
  /// known names of the kind when there is none).
  template <class T>
  PluginPtr<T> create(const std::string& name) const {
    const PluginInfo& info = require(PluginInterface<T>::kind, name);
    return PluginPtr<T>(static_cast<T*>(info.descriptor->create()), info.descriptor->destroy);
  }

 private:
  std::vector<PluginInfo> plugins_;
  std::vector<PluginRefusal> refusals_;
  std::vector<void*> handles_;
};

}  // namespace ff
