// YAML configuration with errors that name the file, the line and the key.
//
//   hx::ConfigNode root = hx::load_config("config/cable.yaml");
//   double a = root.child("frame").get<double>("a");        // required
//   int n = root.get_or<int>("samples", 128);                 // optional
//   double t = root.get_in_range<double>("t_min", 0.0, 1e3);  // checked
//
// Every failure throws hx::ConfigError whose message starts with
// "file:line:" and names the dotted key path and the offending value, e.g.
//   config/cable.yaml:7: frame.a: expected a number, got 'wide'
#pragma once

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hx {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ConfigNode {
 public:
  ConfigNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string key_path);

  /// The mapping entry `key`; throws if it is missing.
  ConfigNode child(const std::string& key) const;
  /// The mapping entry `key`, or nothing when it is absent.
  std::optional<ConfigNode> optional_child(const std::string& key) const;
  bool has(const std::string& key) const;

  /// This node's value as T (double, int, bool, std::string, ...).
  template <typename T>
  T as() const;
  template <typename T>
  T get(const std::string& key) const { return child(key).as<T>(); }
  template <typename T>
  T get_or(const std::string& key, const T& fallback) const {
    auto c = optional_child(key);
    return c ? c->as<T>() : fallback;
  }
  /// A required number within [min, max]; also rejects NaN and infinity.
  template <typename T>
  T get_in_range(const std::string& key, T min, T max) const;
  template <typename T>
  T get_in_range_or(const std::string& key, T min, T max, T fallback) const {
    return has(key) ? get_in_range<T>(key, min, max) : fallback;
  }
  /// A sequence of exactly `count` numbers (count 0: any length).
  std::vector<double> get_vector(const std::string& key, std::size_t count = 0) const;

  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  std::size_t size() const { return node_.size(); }
  /// Element i of a sequence.
  ConfigNode operator[](std::size_t i) const;
  /// The keys of a mapping, in file order.
  std::vector<std::string> keys() const;
  /// Throws naming the first key of this mapping that is not in `allowed`
  /// (catches typos that would otherwise be silently ignored).
  void expect_only_keys(std::initializer_list<const char*> allowed) const;

  int line() const;  // 1-based, 0 when unknown
  const std::string& file() const { return *file_; }
  const std::string& key_path() const { return key_path_; }
  const YAML::Node& yaml() const { return node_; }

  /// Throws ConfigError "file:line: key.path: message".
  [[noreturn]] void fail(const std::string& message) const;

 private:
  std::string scalar_text() const;
  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string key_path_;
};

/// Parses a YAML file. Throws ConfigError naming the file (and the line of a
/// syntax error) when it is missing or malformed.
ConfigNode load_config(const std::string& path);
/// Parses YAML text; `name` stands for the file in messages.
ConfigNode parse_config(const std::string& text, const std::string& name);

/// A path named in `config_file`, relative to that file's directory: `path`
/// itself when it is empty or absolute, or when `config_file` names no
/// directory; otherwise "DIR/path" ("config/cable/gateway.yaml", "platform.yaml"
/// -> "config/cable/platform.yaml"). No file is touched.
std::string resolve_relative_to(const std::string& config_file, const std::string& path);

}  // namespace hx
