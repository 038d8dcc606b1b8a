// Engine settings declared once: each setting is one row — its key (the unit in its suffix:
// _mm, _n_m, _mm_s, …), its default as a scenario would write it, its range in the key's unit,
// the factor from that unit to what the engine uses, and the field it sets — and the defaults
// an engine reports, the parsing of `engine.settings`, the range checks and the messages all
// come from that table. A default thus means exactly what writing it out means: the value the
// engine gets from an omitted key is the parsed default text, bit for bit.
//
// Part of the plugin SDK (a utility: compiled into the engine plugin, never crossing the
// boundary). Errors are std::invalid_argument("settings.<key>: …"), which core reports with
// the scenario file.
#pragma once
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "fingerforge/sdk/engine.hpp"
#include "fingerforge/sdk/number_text.hpp"

namespace ff {

template <class S>
struct SettingSpec {
  const char* key;
  const char* default_text;
  double lo = 0, hi = 0;  ///< range of a number, in the key's unit (for a flag: 0–1)
  double to_si = 1;       ///< the field's value = the key's value × to_si
  /// number (double), whole number (int, truncated), flag (bool: ≠ 0) or choice (string)
  std::variant<double S::*, int S::*, bool S::*, std::string S::*> field;
  std::vector<std::string> choices = {};  ///< the values a choice may take
};

/// The key → default text map an engine reports (Engine::default_settings).
template <class S>
std::map<std::string, std::string> setting_defaults(const std::vector<SettingSpec<S>>& table) {
  std::map<std::string, std::string> out;
  for (const SettingSpec<S>& row : table) out[row.key] = row.default_text;
  return out;
}

namespace detail {
template <class S>
void apply_setting(S& out, const SettingSpec<S>& row, const std::string& value, const std::string& engine) {
  if (auto f = std::get_if<std::string S::*>(&row.field)) {
    for (const std::string& c : row.choices)
      if (c == value) {
        out.*(*f) = value;
        return;
      }
    std::string known;
    for (const std::string& c : row.choices) known += (known.empty() ? "" : ", ") + c;
    throw std::invalid_argument("settings." + std::string(row.key) + ": '" + value + "' is not a " + engine + " " +
                                row.key + "; known: " + known);
  }
  const double v = setting_number(row.key, value, row.lo, row.hi);
  if (auto f = std::get_if<double S::*>(&row.field)) out.*(*f) = v * row.to_si;
  else if (auto i = std::get_if<int S::*>(&row.field)) out.*(*i) = static_cast<int>(v);
  else if (auto b = std::get_if<bool S::*>(&row.field)) out.*(*b) = v != 0;
}
}  // namespace detail

/// Every setting at its default, then the given ones over them. Throws std::invalid_argument
/// for an unknown key (listing the known ones), a value out of range or not one of the choices.
template <class S>
S parse_settings(const std::vector<SettingSpec<S>>& table, const std::map<std::string, std::string>& given,
                 const std::string& engine) {
  S out{};
  for (const SettingSpec<S>& row : table) detail::apply_setting(out, row, row.default_text, engine);
  for (const auto& [key, value] : given) {
    const SettingSpec<S>* row = nullptr;
    for (const SettingSpec<S>& r : table)
      if (key == r.key) row = &r;
    if (!row) throw unknown_setting(engine, key, setting_defaults(table));
    detail::apply_setting(out, *row, value, engine);
  }
  return out;
}

/// The settings every engine with core's rack coupling and tracked contacts has (rack_drive,
/// finger_coupling.hpp; ContactQuery::find_tracked), for a settings struct with these fields.
template <class S>
void add_shared_settings(std::vector<SettingSpec<S>>& table) {
  table.push_back({"coupling_gain", "50", 0, 1e4, 1, &S::coupling_gain});                // 1/s: finger-centring feedback
  table.push_back({"coupling_stiffness_n_m", "1e3", 0, 1e6, 1, &S::coupling_stiffness});  // the rack as a spring
  table.push_back({"coupling_damping_n_s_m", "20", 0, 1e3, 1, &S::coupling_damping});
  table.push_back({"contact_tracking_mm", "0.001", 0, 1, 1e-3, &S::contact_tracking_m});  // 0: contacts found every step
}

/// The compiled model of an engine for which compiling is parsing its settings (all three engines
/// here: what else a world needs is cheap to make, docs/performance.md): the description and its
/// parsed settings, shared by every world made of it. WorldT is constructed from
/// std::shared_ptr<const SettingsModel<S, WorldT>> and keeps it, so the model outlives its worlds.
template <class S, class WorldT>
class SettingsModel final : public Model, public std::enable_shared_from_this<SettingsModel<S, WorldT>> {
 public:
  SettingsModel(const ModelDesc& d, const std::vector<SettingSpec<S>>& table, const std::string& engine)
      : desc_(d), settings_(parse_settings(table, d.settings, engine)) {}
  const ModelDesc& desc() const override { return desc_; }
  std::unique_ptr<World> make_world() const override { return std::make_unique<WorldT>(this->shared_from_this()); }
  const S& settings() const { return settings_; }

 private:
  ModelDesc desc_;
  S settings_;
};

}  // namespace ff
