#include "hx/scene/served_devices.h"

#include <algorithm>
#include <stdexcept>

#include "hx/core/topic_registry.h"

namespace hx::scene {
namespace {

std::vector<std::string_view> split_at_commas(std::string_view list) {
  std::vector<std::string_view> names;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = list.find(',', start);
    names.push_back(list.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return names;
    start = comma + 1;
  }
}

}  // namespace

std::string device_list_error(std::string_view list) {
  if (list == kNoDevices) return "";
  if (list.empty()) return "expected one or more device names separated by commas (right,left), got an empty list";
  const std::vector<std::string_view> names = split_at_commas(list);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == kNoDevices)
      return "'" + std::string(list) + "': none means no device, and is given alone";
    if (const std::string why = device_name_error(names[i]); !why.empty())
      return "'" + std::string(names[i]) + "' in '" + std::string(list) + "': " + why;
    if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(i), names[i]) !=
        names.begin() + static_cast<std::ptrdiff_t>(i))
      return "'" + std::string(names[i]) + "' is named twice in '" + std::string(list) + "'";
  }
  return "";
}

std::vector<std::string> parse_device_list(std::string_view option, std::string_view list) {
  if (const std::string why = device_list_error(list); !why.empty())
    throw std::invalid_argument(std::string(option) + ": " + why);
  std::vector<std::string> names;
  if (list == kNoDevices) return names;
  for (const std::string_view name : split_at_commas(list)) names.emplace_back(name);
  return names;
}

std::string instance_figure(std::string_view base, std::string_view device, std::string_view default_device) {
  std::string name(base);
  if (device != default_device) name.append("_").append(device);
  return name;
}

}  // namespace hx::scene
