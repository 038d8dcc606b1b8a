#include "yaml_fields.hpp"

#include <cmath>
#include <sstream>

namespace ff::yaml {

std::string location(const std::filesystem::path& file, const YAML::Mark& m) {
  std::ostringstream os;
  os << file.string();
  if (m.line >= 0) os << ":" << m.line + 1 << ":" << m.column + 1;
  return os.str();
}

Fields::Fields(const YAML::Node& node, std::string path, const std::filesystem::path& file)
    : node_(node), path_(std::move(path)), file_(file) {
  if (!node_.IsMap()) fail(node_, path_.empty() ? "(top level)" : path_, "a map of key: value was expected");
}

void Fields::fail(const YAML::Node& at, const std::string& field, const std::string& what) const {
  throw InputError(location(file_, at.Mark()) + ": " + field + ": " + what);
}

void Fields::fail_key(const std::string& key, const std::string& what) const {
  const YAML::Node n = node_[key];
  fail(n.IsDefined() ? n : node_, field(key), what);
}

bool Fields::has(const std::string& key) const { return node_[key].IsDefined() && !node_[key].IsNull(); }

std::string Fields::key_name(const YAML::Node& key) const {
  if (!key.IsScalar()) fail(key, path_.empty() ? "(top level)" : path_, "a key must be a plain name, not a list or a map");
  return key.Scalar();
}

std::vector<std::string> Fields::keys() const {
  std::vector<std::string> k;
  for (const auto& kv : node_) k.push_back(key_name(kv.first));
  return k;
}

YAML::Node Fields::node(const std::string& key, bool required) {
  used_.insert(key);
  YAML::Node n = node_[key];
  if (required && (!n.IsDefined() || n.IsNull())) {
    // A key with the same stem but another suffix is almost always a wrong unit (mass_kg for
    // mass_g): say so at that key's line rather than only "missing".
    const std::string stem = key.substr(0, key.rfind('_'));
    for (const auto& kv : node_) {
      const std::string k = key_name(kv.first);
      if (k != key && k.substr(0, k.rfind('_')) == stem)
        fail(kv.first, field(k), "unknown key; expected '" + key + "' (units are part of the key name)");
    }
    fail(node_, field(key), "required field is missing");
  }
  return n;
}

Fields Fields::map(const std::string& key) {
  YAML::Node n = node(key);
  if (!n.IsMap()) fail(n, field(key), "a map was expected");
  return Fields(n, field(key), file_);
}

double Fields::number(const std::string& key, std::optional<double> fallback) {
  YAML::Node n = node(key, !fallback.has_value());
  if (!n.IsDefined() || n.IsNull()) return *fallback;
  if (!n.IsScalar()) fail(n, field(key), "a number was expected");
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(n, field(key), "'" + n.Scalar() + "' is not a number; a number was expected");
  }
  if (!std::isfinite(v)) fail(n, field(key), "a finite number was expected");
  return v;
}

double Fields::number_in(const std::string& key, double lo, double hi, std::optional<double> fallback, bool open_lo) {
  const double v = number(key, fallback);
  if ((open_lo ? v <= lo : v < lo) || v > hi) {
    std::ostringstream os;
    os << v << " is out of range; a value in " << (open_lo ? "(" : "[") << lo << ", " << hi << "] was expected";
    fail_key(key, os.str());
  }
  return v;
}

int Fields::integer_in(const std::string& key, int lo, int hi, std::optional<int> fallback) {
  YAML::Node n = node(key, !fallback.has_value());
  if (!n.IsDefined() || n.IsNull()) return *fallback;
  long v = 0;
  try {
    v = n.as<long>();
  } catch (const YAML::Exception&) {
    fail(n, field(key), "'" + (n.IsScalar() ? n.Scalar() : std::string("?")) + "' is not an integer; an integer was expected");
  }
  if (v < lo || v > hi)
    fail(n, field(key), std::to_string(v) + " is out of range; an integer in [" + std::to_string(lo) + ", " +
                            std::to_string(hi) + "] was expected");
  return static_cast<int>(v);
}

std::string Fields::string(const std::string& key, std::optional<std::string> fallback) {
  YAML::Node n = node(key, !fallback.has_value());
  if (!n.IsDefined() || n.IsNull()) return *fallback;
  if (!n.IsScalar()) fail(n, field(key), "a string was expected");
  return n.Scalar();
}

std::string Fields::choice(const std::string& key, const std::vector<std::string>& options,
                           std::optional<std::string> fallback) {
  const std::string v = string(key, fallback);
  for (const auto& o : options)
    if (o == v) return v;
  std::string list;
  for (const auto& o : options) list += (list.empty() ? "" : ", ") + o;
  fail_key(key, "'" + v + "' is not one of: " + list);
}

bool Fields::boolean(const std::string& key, std::optional<bool> fallback) {
  YAML::Node n = node(key, !fallback.has_value());
  if (!n.IsDefined() || n.IsNull()) return *fallback;
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(n, field(key), "true or false was expected");
  }
}

std::vector<double> Fields::numbers(const std::string& key, std::size_t count) {
  YAML::Node n = node(key);
  if (!n.IsSequence() || n.size() != count)
    fail(n, field(key), "a list of " + std::to_string(count) + " numbers was expected");
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) {
    try {
      out.push_back(n[i].as<double>());
    } catch (const YAML::Exception&) {
      fail(n[i], field(key) + "[" + std::to_string(i) + "]", "a number was expected");
    }
    if (!std::isfinite(out.back())) fail(n[i], field(key) + "[" + std::to_string(i) + "]", "a finite number was expected");
  }
  return out;
}

void Fields::finish(const std::vector<std::string>& also_allowed) {
  for (const auto& kv : node_) {
    const std::string k = key_name(kv.first);
    if (used_.count(k) || std::find(also_allowed.begin(), also_allowed.end(), k) != also_allowed.end()) continue;
    std::string list;
    for (const auto& u : used_) list += (list.empty() ? "" : ", ") + u;
    for (const auto& u : also_allowed) list += (list.empty() ? "" : ", ") + u;
    fail(kv.first, field(k), "unknown key; expected one of: " + list);
  }
}

}  // namespace ff::yaml
