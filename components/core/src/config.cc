#include "hx/core/config.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <type_traits>

namespace hx {

namespace {


template <typename T>
const char* expected_label() {
  if constexpr (std::is_same_v<T, bool>) return "true or false";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_floating_point_v<T>) return "a number";
  else return "a string";
}

}  // namespace

ConfigNode::ConfigNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string key_path)
    : node_(std::move(node)), file_(std::move(file)), key_path_(std::move(key_path)) {}

int ConfigNode::line() const {
  const YAML::Mark mark = node_.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

void ConfigNode::fail(const std::string& message) const {
  std::ostringstream out;
  out << *file_;
  if (line() > 0) out << ':' << line();
  out << ": " << (key_path_.empty() ? std::string("(top level)") : key_path_) << ": " << message;
  throw ConfigError(out.str());
}

bool ConfigNode::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

ConfigNode ConfigNode::child(const std::string& key) const {
  if (!node_.IsMap()) fail("expected a mapping with key '" + key + "'");
  YAML::Node c = node_[key];
  if (!c.IsDefined() || c.IsNull()) fail("missing required key '" + key + "'");
  return ConfigNode(c, file_, key_path_.empty() ? key : key_path_ + "." + key);
}

std::optional<ConfigNode> ConfigNode::optional_child(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return child(key);
}

ConfigNode ConfigNode::operator[](std::size_t i) const {
  if (!node_.IsSequence()) fail("expected a sequence");
  if (i >= node_.size()) fail("index " + std::to_string(i) + " out of range");
  return ConfigNode(node_[i], file_, key_path_ + "[" + std::to_string(i) + "]");
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) fail("expected a mapping");
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

void ConfigNode::expect_only_keys(std::initializer_list<const char*> allowed) const {
  if (!node_.IsMap()) fail("expected a mapping");
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      ConfigNode(kv.first, file_, key_path_.empty() ? key : key_path_ + "." + key)
          .fail("unknown key '" + key + "' (allowed: " + list + ")");
    }
  }
}

std::string ConfigNode::scalar_text() const {
  if (node_.IsScalar()) return node_.Scalar();
  if (node_.IsSequence()) return "a sequence";
  if (node_.IsMap()) return "a mapping";
  return "nothing";
}

template <typename T>
T ConfigNode::as() const {
  if (!node_.IsScalar()) fail(std::string("expected ") + expected_label<T>() + ", got " + scalar_text());
  T value{};
  try {
    value = node_.as<T>();
  } catch (const YAML::Exception&) {
    fail(std::string("expected ") + expected_label<T>() + ", got '" + node_.Scalar() + "'");
  }
  return value;
}

template <typename T>
T ConfigNode::get_in_range(const std::string& key, T min, T max) const {
  ConfigNode c = child(key);
  const T value = c.as<T>();
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value)) c.fail("expected a finite number, got '" + c.scalar_text() + "'");
  }
  if (value < min || value > max) {
    std::ostringstream range;
    range << "value " << c.scalar_text() << " is out of range [" << min << ", " << max << "]";
    c.fail(range.str());
  }
  return value;
}

std::vector<double> ConfigNode::get_vector(const std::string& key, std::size_t count) const {
  ConfigNode c = child(key);
  if (!c.is_sequence()) c.fail("expected a sequence of numbers, got " + c.scalar_text());
  if (count != 0 && c.size() != count)
    c.fail("expected " + std::to_string(count) + " numbers, got " + std::to_string(c.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double v = c[i].as<double>();
    if (!std::isfinite(v)) c[i].fail("expected a finite number");
    out.push_back(v);
  }
  return out;
}

#define HX_CONFIG_INSTANTIATE(T)                                                   \
  template T ConfigNode::as<T>() const;                                            \
  template T ConfigNode::get_in_range<T>(const std::string&, T, T) const;
HX_CONFIG_INSTANTIATE(double)
HX_CONFIG_INSTANTIATE(float)
HX_CONFIG_INSTANTIATE(int)
HX_CONFIG_INSTANTIATE(long)
HX_CONFIG_INSTANTIATE(unsigned)
HX_CONFIG_INSTANTIATE(unsigned long)
#undef HX_CONFIG_INSTANTIATE
template bool ConfigNode::as<bool>() const;
template std::string ConfigNode::as<std::string>() const;

ConfigNode parse_config(const std::string& text, const std::string& name) {
  auto file = std::make_shared<const std::string>(name);
  try {
    return ConfigNode(YAML::Load(text), file, "");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
}

ConfigNode load_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open configuration file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), path);
}

std::string resolve_relative_to(const std::string& config_file, const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  const std::size_t slash = config_file.rfind('/');
  return slash == std::string::npos ? path : config_file.substr(0, slash + 1) + path;
}

}  // namespace hx
