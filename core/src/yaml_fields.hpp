// Strict reading of YAML maps: every key must be known, every value the right type and range.
// Errors carry file:line:column and the dotted path of the field.
#pragma once
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "fingerforge/sdk/error.hpp"

namespace ff::yaml {

class Fields {
 public:
  Fields(const YAML::Node& node, std::string path, const std::filesystem::path& file);
  ~Fields() noexcept(false) {}

  bool has(const std::string& key) const;
  YAML::Node node(const std::string& key, bool required = true);
  Fields map(const std::string& key);
  double number(const std::string& key, std::optional<double> fallback = std::nullopt);
  /// A number in [lo, hi]; `open_lo` makes the lower bound exclusive.
  double number_in(const std::string& key, double lo, double hi, std::optional<double> fallback = std::nullopt,
                   bool open_lo = false);
  int integer_in(const std::string& key, int lo, int hi, std::optional<int> fallback = std::nullopt);
  std::string string(const std::string& key, std::optional<std::string> fallback = std::nullopt);
  std::string choice(const std::string& key, const std::vector<std::string>& options,
                     std::optional<std::string> fallback = std::nullopt);
  bool boolean(const std::string& key, std::optional<bool> fallback = std::nullopt);
  std::vector<double> numbers(const std::string& key, std::size_t count);
  /// Throws for keys that were never asked for, naming the allowed ones.
  void finish(const std::vector<std::string>& also_allowed = {});
  /// Keys of the map in file order.
  std::vector<std::string> keys() const;

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field, const std::string& what) const;
  /// The text of a map key; a key that is not a plain scalar (a list, a map, `? complex`) is an error.
  std::string key_name(const YAML::Node& key) const;
  [[noreturn]] void fail_key(const std::string& key, const std::string& what) const;
  const std::string& path() const { return path_; }
  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::filesystem::path& file() const { return file_; }

 private:
  YAML::Node node_;
  std::string path_;
  std::filesystem::path file_;
  std::set<std::string> used_;
};

std::string location(const std::filesystem::path& file, const YAML::Mark& m);

}  // namespace ff::yaml
