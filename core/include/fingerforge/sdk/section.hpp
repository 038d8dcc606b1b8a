// A plugin's own part of a scenario: the YAML below `fingers.<name>:` as core read it, and the
// strict reader a plugin validates it with. Core does not interpret these sections; the
// fingers plugin whose name or alias is <name> does (FingerGenerator::parameters is called for
// every section at load), with errors in the same form as core's own: "file:line:column:
// fingers.pfo.timeout_s: what was expected".
//
// Part of the plugin SDK (header-only); versioned with the fingers interface.
#pragma once
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "fingerforge/sdk/error.hpp"
#include "fingerforge/sdk/number_text.hpp"

namespace ff {

/// One YAML node: a scalar (its text), a sequence or a map (keys in file order, values beside).
struct SectionNode {
  enum class Kind { Null, Scalar, Sequence, Map };
  Kind kind = Kind::Null;
  std::string scalar;
  std::vector<std::string> keys;   ///< a map's keys, in file order
  std::vector<SectionNode> items;  ///< a map's values (beside keys) or a sequence's elements
  int line = 0, column = 0;        ///< 1-based, where the node starts; 0 if unknown

  const SectionNode* find(const std::string& key) const {
    for (std::size_t i = 0; i < keys.size(); ++i)
      if (keys[i] == key) return &items[i];
    return nullptr;
  }
};

/// Strict reading of one map of a section: every key must be asked for, every value the right
/// type and range.
class SectionFields {
 public:
  SectionFields(const SectionNode& node, std::string path, std::filesystem::path file)
      : node_(node), path_(std::move(path)), file_(std::move(file)) {
    if (node_.kind != SectionNode::Kind::Map) fail(node_, path_, "a map of key: value was expected");
  }

  bool has(const std::string& key) const {
    const SectionNode* n = node_.find(key);
    return n && n->kind != SectionNode::Kind::Null;
  }
  std::string field(const std::string& key) const { return path_ + "." + key; }
  const std::filesystem::path& file() const { return file_; }

  [[noreturn]] void fail(const SectionNode& at, const std::string& field, const std::string& what) const {
    std::ostringstream os;
    os << file_.string();
    if (at.line > 0) os << ':' << at.line << ':' << at.column;
    throw InputError(os.str() + ": " + field + ": " + what);
  }
  [[noreturn]] void fail_key(const std::string& key, const std::string& what) const {
    const SectionNode* n = node_.find(key);
    fail(n ? *n : node_, field(key), what);
  }

  /// The value of a key (marked as read); nullptr for a missing or empty optional one.
  const SectionNode* node(const std::string& key, bool required) {
    used_.insert(key);
    const SectionNode* n = node_.find(key);
    if (n && n->kind != SectionNode::Kind::Null) return n;
    if (required) fail(node_, field(key), "required field is missing");
    return nullptr;
  }
  SectionFields map(const std::string& key) {
    const SectionNode* n = node(key, true);
    if (n->kind != SectionNode::Kind::Map) fail(*n, field(key), "a map was expected");
    return SectionFields(*n, field(key), file_);
  }
  double number(const std::string& key, std::optional<double> fallback = std::nullopt) {
    const SectionNode* n = node(key, !fallback);
    if (!n) return *fallback;
    if (n->kind != SectionNode::Kind::Scalar) fail(*n, field(key), "a number was expected");
    const std::optional<double> v = parse_number(n->scalar);
    if (!v) fail(*n, field(key), "'" + n->scalar + "' is not a number; a number was expected");
    return *v;
  }
  double number_in(const std::string& key, double lo, double hi, std::optional<double> fallback = std::nullopt) {
    const double v = number(key, fallback);
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << v << " is out of range; a value in [" << lo << ", " << hi << "] was expected";
      fail_key(key, os.str());
    }
    return v;
  }
  bool boolean(const std::string& key, std::optional<bool> fallback = std::nullopt) {
    const SectionNode* n = node(key, !fallback);
    if (!n) return *fallback;
    std::string t = n->kind == SectionNode::Kind::Scalar ? n->scalar : "";
    for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (t == "true" || t == "yes" || t == "on" || t == "y") return true;
    if (t == "false" || t == "no" || t == "off" || t == "n") return false;
    fail(*n, field(key), "true or false was expected");
  }
  std::string string(const std::string& key, std::optional<std::string> fallback = std::nullopt) {
    const SectionNode* n = node(key, !fallback);
    if (!n) return *fallback;
    if (n->kind != SectionNode::Kind::Scalar) fail(*n, field(key), "a string was expected");
    return n->scalar;
  }
  /// A file named relative to the scenario's folder (or absolute), with one of the extensions
  /// (lower case, with the dot), that exists.
  std::filesystem::path existing_file(const std::string& key, const std::vector<std::string>& extensions) {
    const std::string s = string(key);
    const std::filesystem::path p = std::filesystem::path(s).is_absolute() ? std::filesystem::path(s) : file_.parent_path() / s;
    std::string ext = p.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end()) {
      std::string list;
      for (const auto& e : extensions) list += (list.empty() ? "" : ", ") + e;
      fail_key(key, "'" + s + "' has extension '" + ext + "'; one of " + list + " was expected");
    }
    if (!std::filesystem::is_regular_file(p)) fail_key(key, "file '" + p.string() + "' does not exist");
    return p;
  }
  /// The map's keys in file order.
  const std::vector<std::string>& keys() const { return node_.keys; }
  /// Throws for keys that were never asked for, naming the allowed ones.
  void finish() const {
    for (std::size_t i = 0; i < node_.keys.size(); ++i) {
      if (used_.count(node_.keys[i])) continue;
      std::string list;
      for (const auto& u : used_) list += (list.empty() ? "" : ", ") + u;
      fail(node_.items[i], field(node_.keys[i]), "unknown key; expected one of: " + list);
    }
  }

 private:
  const SectionNode& node_;
  std::string path_;
  std::filesystem::path file_;
  std::set<std::string> used_;
};

}  // namespace ff
