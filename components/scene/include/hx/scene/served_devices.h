// The devices one hx_scene_service serves (docs/architecture.md, "The
// scene"): every glove and every platform of the lab, in one scene, named
// on the command line as lists (--gloves right,left --platforms a,b).
// Each glove and each platform is answered on its own topics, in its own
// strand, with its own figures in hx status (instance_figure).
//
//   device_list_error("right,Left")   // "'Left': a device name starts with a lower-case letter"
//   parse_device_list("--gloves", "right,left")   // {"right", "left"}
//   instance_figure("curve_query", "left", "right")   // "curve_query_left"
//   instance_figure("curve_query", "right", "right")  // "curve_query" (the default glove's, as before)
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace hx::scene {

/// The list that names no device: this service answers none of that kind
/// (--platforms none: the platform's environment is another node's, as
/// hx_demo_environment --world in the grasp and lift).
inline constexpr std::string_view kNoDevices = "none";

/// Empty when `list` is a comma-separated list of one or more distinct
/// device names (hx::device_name_error), or kNoDevices; else why not, naming the value.
std::string device_list_error(std::string_view list);
/// The names in `list`, in its order (none for kNoDevices). Throws std::invalid_argument
/// "OPTION: why" (device_list_error) for a list that is not one.
std::vector<std::string> parse_device_list(std::string_view option, std::string_view list);
/// The name of a figure (histogram, counter) of the instance `device` in
/// hx status: `base` for the default instance `default_device` (every
/// single-device lab, bench and test reads the names it read before),
/// `base`_`device` for every other.
std::string instance_figure(std::string_view base, std::string_view device, std::string_view default_device);

}  // namespace hx::scene
