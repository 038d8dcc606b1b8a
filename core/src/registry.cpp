#include "fingerforge/registry.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "fingerforge/sdk/engine.hpp"
#include "fingerforge/sdk/error.hpp"
#include "fingerforge/sdk/fingers.hpp"
#include "fingerforge/sdk/optimizer.hpp"

namespace ff {

std::uint32_t interface_version(PluginKind k) {
  switch (k) {
    case PluginKind::Engine: return FF_SDK_ENGINE_VERSION;
    case PluginKind::Fingers: return FF_SDK_FINGERS_VERSION;
    case PluginKind::Optimizer: return FF_SDK_OPTIMIZER_VERSION;
  }
  return 0;
}

const char* to_string(PluginKind k) {
  switch (k) {
    case PluginKind::Engine: return "engine";
    case PluginKind::Fingers: return "fingers";
    case PluginKind::Optimizer: return "optimizer";
  }
  return "?";
}

bool PluginInfo::has(const std::string& c) const {
  return std::find(capabilities.begin(), capabilities.end(), c) != capabilities.end();
}

Registry::~Registry() {
  // Handles stay open for the process's life on purpose: instances created by a plugin may
  // outlive the registry (static destruction order), and unloading code they still use crashes.
}

std::vector<std::filesystem::path> Registry::default_search_path() {
  std::vector<std::filesystem::path> path{FF_PLUGIN_BUILD_DIR, FF_PLUGIN_INSTALL_DIR};
  if (const char* env = std::getenv("FINGERFORGE_PLUGIN_PATH")) {
    std::string s(env);
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t end = std::min(s.find(':', start), s.size());
      if (end > start) path.emplace_back(s.substr(start, end - start));
      start = end + 1;
    }
  }
  return path;
}

Registry& Registry::global() {
  static Registry* r = [] {
    auto* reg = new Registry();  // never destroyed: see ~Registry
    reg->scan(default_search_path());
    return reg;
  }();
  return *r;
}

void Registry::scan(const std::vector<std::filesystem::path>& folders) {
  std::vector<std::filesystem::path> seen;
  for (const auto& folder : folders) {
    std::error_code ec;
    if (!std::filesystem::is_directory(folder, ec)) continue;
    const auto canon = std::filesystem::weakly_canonical(folder, ec);
    if (std::find(seen.begin(), seen.end(), canon) != seen.end()) continue;  // same folder twice
    seen.push_back(canon);
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ec))
      if (entry.path().extension() == ".so") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) load(f);
  }
}

bool Registry::load(const std::filesystem::path& file) {
  std::string declared_name;
  int declared_kind = 0;
  auto refuse = [&](const std::string& reason) {
    refusals_.push_back({file, reason, declared_name, declared_kind});
    return false;
  };
  void* h = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* err = dlerror();
    return refuse(std::string("dlopen failed: ") + (err ? err : "unknown error"));
  }
  dlerror();
  auto entry = reinterpret_cast<ff_plugin_entry_fn>(dlsym(h, FINGERFORGE_PLUGIN_ENTRY_NAME));
  if (!entry) {
    dlclose(h);
    return refuse("no entry point '" FINGERFORGE_PLUGIN_ENTRY_NAME "' (not a fingerforge plugin)");
  }
  const ff_plugin_descriptor* d = entry();
  if (d && d->api_version == FINGERFORGE_PLUGIN_API_VERSION && d->descriptor_size == sizeof(ff_plugin_descriptor)) {
    // the layout is ours: the declared name and kind can be read, so that a request for this
    // plugin by name is told why it was refused (copied now: the strings die with dlclose)
    declared_name = d->name ? d->name : "";
    declared_kind = d->kind;
  }
  std::ostringstream why;
  if (!d) {
    why << "entry point returned no descriptor";
  } else if (d->api_version != FINGERFORGE_PLUGIN_API_VERSION) {
    why << "plugin API version " << d->api_version << ", but this fingerforge has version "
        << FINGERFORGE_PLUGIN_API_VERSION << "; rebuild the plugin against this fingerforge";
  } else if (d->descriptor_size != sizeof(ff_plugin_descriptor)) {
    why << "descriptor size " << d->descriptor_size << " bytes, but this fingerforge expects "
        << sizeof(ff_plugin_descriptor) << "; rebuild the plugin against this fingerforge";
  } else if (d->kind != FF_PLUGIN_ENGINE && d->kind != FF_PLUGIN_FINGERS && d->kind != FF_PLUGIN_OPTIMIZER) {
    why << "unknown plugin kind " << d->kind << "; engine (1), fingers (2) or optimizer (3) expected";
  } else if (d->interface_version != interface_version(static_cast<PluginKind>(d->kind))) {
    const auto k = static_cast<PluginKind>(d->kind);
    why << "built against version " << d->interface_version << " of the " << to_string(k)
        << " interface, but this fingerforge has version " << interface_version(k)
        << " (fingerforge/sdk/); rebuild the plugin against this fingerforge's SDK";
  } else if (!d->name || !*d->name || !d->create || !d->destroy) {
    why << "descriptor lacks a name or a factory";
  }
  if (!why.str().empty()) {
    dlclose(h);
    return refuse(why.str());
  }
  const auto kind = static_cast<PluginKind>(d->kind);
  std::vector<std::string> names{d->name};
  for (const char* const* a = d->aliases; a && *a; ++a) names.emplace_back(*a);
  for (const std::string& n : names)
    if (const PluginInfo* other = find(kind, n)) {
      // the message is built before dlclose: the descriptor's strings live in the closed library
      const std::string reason = std::string("duplicate ") + to_string(kind) + " plugin name '" + n +
                                 "': already taken by '" + other->name + "' from " + other->path.string() +
                                 "; the plugin '" + d->name + "' at " + file.string() + " is ignored";
      dlclose(h);
      return refuse(reason);
    }
  PluginInfo info;
  info.kind = kind;
  info.name = d->name;
  info.version = d->version ? d->version : "";
  info.description = d->description ? d->description : "";
  for (const char* const* c = d->capabilities; c && *c; ++c) info.capabilities.emplace_back(*c);
  info.aliases.assign(names.begin() + 1, names.end());
  info.path = file;
  info.descriptor = d;
  plugins_.push_back(std::move(info));
  handles_.push_back(h);
  return true;
}

const PluginInfo* Registry::find(PluginKind kind, const std::string& name) const {
  for (const auto& p : plugins_)
    if (p.kind == kind && (p.name == name || std::find(p.aliases.begin(), p.aliases.end(), name) != p.aliases.end()))
      return &p;
  return nullptr;
}

std::vector<std::string> Registry::names(PluginKind kind) const {
  std::vector<std::string> out;
  for (const auto& p : plugins_)
    if (p.kind == kind) out.push_back(p.name);
  return out;
}

std::string Registry::known_names(PluginKind kind) const {
  std::string known;
  for (const auto& p : plugins_) {
    if (p.kind != kind) continue;
    known += (known.empty() ? "" : ", ") + p.name;
    for (std::size_t i = 0; i < p.aliases.size(); ++i) known += (i ? ", " : " (also ") + p.aliases[i];
    if (!p.aliases.empty()) known += ")";
  }
  return known;
}

const PluginInfo& Registry::require(PluginKind kind, const std::string& name) const {
  if (const PluginInfo* p = find(kind, name)) return *p;
  for (const auto& r : refusals_)
    if (r.kind == static_cast<int>(kind) && r.name == name)
      throw InputError(std::string(to_string(kind)) + " '" + name + "' was found at " + r.path.string() +
                       " but refused: " + r.reason);
  const std::string known = known_names(kind);
  // a refused plugin whose descriptor could not be read might be the one asked for: say where
  std::string unreadable;
  for (const auto& r : refusals_)
    if (r.kind == 0) unreadable += (unreadable.empty() ? "" : ", ") + r.path.string();
  throw InputError(std::string("unknown ") + to_string(kind) + " '" + name + "'; known: " +
                   (known.empty() ? "(none found; see `fingerforge plugins`)" : known) +
                   (unreadable.empty() ? "" : "; refused without a readable name: " + unreadable +
                                                  " (`fingerforge plugins` says why)"));
}

}  // namespace ff
