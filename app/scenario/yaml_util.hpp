#pragma once
// yaml-cpp helpers whose every error names the file, the line and the key:
//   "assets/scenarios/x.yaml:12: key 'law.kappa': expected a number, got 'abc'"
#include <yaml-cpp/yaml.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hosm::app {

/// An error in user input (scenario, model, option). main() prints what() and exits 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A YAML node together with where it came from, for messages.
struct YamlRef {
  YAML::Node node;
  std::string file;
  std::string path;  // dotted key path, e.g. "plant.friction"

  [[nodiscard]] int line() const { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }
  [[nodiscard]] std::string where() const;  // "file:line: key 'path'"
  [[noreturn]] void fail(const std::string& what) const;

  [[nodiscard]] bool has(const std::string& key) const;
  [[nodiscard]] YamlRef child(const std::string& key) const;  // fails if missing
  [[nodiscard]] std::optional<YamlRef> maybe(const std::string& key) const;

  [[nodiscard]] double as_double() const;  // finite numbers only
  [[nodiscard]] int as_int() const;
  [[nodiscard]] bool as_bool() const;
  [[nodiscard]] std::string as_string() const;
  [[nodiscard]] std::vector<double> as_doubles() const;  // a sequence (or one number)

  [[nodiscard]] double get_double(const std::string& key, std::optional<double> dflt = {}) const;
  [[nodiscard]] int get_int(const std::string& key, std::optional<int> dflt = {}) const;
  [[nodiscard]] bool get_bool(const std::string& key, std::optional<bool> dflt = {}) const;
  [[nodiscard]] std::string get_string(const std::string& key, std::optional<std::string> dflt = {}) const;
  [[nodiscard]] std::vector<double> get_doubles(const std::string& key,
                                                std::optional<std::vector<double>> dflt = {}) const;
  /// Fails on any key of this map not in `known` (catches typos such as 'kapa').
  void check_keys(const std::vector<std::string>& known) const;
};

/// node.key as a number > 0 (or >= 0); fails naming file, line and key otherwise.
[[nodiscard]] double get_positive(const YamlRef& node, const std::string& key, std::optional<double> dflt = {});
[[nodiscard]] double get_non_negative(const YamlRef& node, const std::string& key, std::optional<double> dflt = {});

/// Loads a YAML file; a syntax error becomes an InputError with file:line:column.
[[nodiscard]] YamlRef load_yaml_file(const std::string& file);

}  // namespace hosm::app
