// Numbers and lists written as text (engine settings, --param, --offset, --engines): the whole
// text must be one finite number, or it is not a number. Header-only and C++17, for plugins too.
#pragma once
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ff {

/// The non-empty items of a comma-separated list ("ode,,bullet" → ode, bullet).
inline std::vector<std::string> comma_list(const std::string& text) {
  std::vector<std::string> out;
  for (std::size_t p = 0; p <= text.size();) {
    const std::size_t q = std::min(text.find(',', p), text.size());
    if (q > p) out.push_back(text.substr(p, q - p));
    p = q + 1;
  }
  return out;
}

inline std::optional<double> parse_number(const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// An engine setting's value in [lo, hi]; std::invalid_argument naming the key otherwise.
inline double setting_number(const std::string& key, const std::string& value, double lo, double hi) {
  const std::optional<double> v = parse_number(value);
  if (!v || !(*v >= lo && *v <= hi))
    throw std::invalid_argument("settings." + key + ": '" + value + "' is not a number in [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  return *v;
}

/// The error for a setting an engine does not know, listing the ones it does.
inline std::invalid_argument unknown_setting(const std::string& engine, const std::string& key,
                                             const std::map<std::string, std::string>& defaults) {
  std::string known;
  for (const auto& [k, v] : defaults) known += (known.empty() ? "" : ", ") + k;
  return std::invalid_argument("settings." + key + ": unknown " + engine + " setting; known: " + known);
}

}  // namespace ff
