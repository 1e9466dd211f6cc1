// Where a node finds its default configuration files.
//
//   std::string file = hx::default_config_path("cable/gateway.yaml");
//
// The configuration directory is, in this order:
//   1. $HX_CONFIG_DIR, when set and not empty (a deployment's own files);
//   2. the config/ folder of the source tree this build was made from
//      (baked in once, as HX_SOURCE_CONFIG_DIR of hx_core_util).
// An installed hx will find its files relative to the executable
// (<exe>/../share/hx/config) between the two: one more entry in
// config_directory_candidates(), taken when it exists.
#pragma once

#include <string>
#include <vector>

namespace hx {

/// The configuration directories after $HX_CONFIG_DIR, most specific first.
std::vector<std::string> config_directory_candidates();

/// $HX_CONFIG_DIR when set; else the first candidate that exists; else the
/// last candidate (so that a missing file's message names where it looked).
std::string config_directory();

/// `relative` (e.g. "cable/gateway.yaml") in config_directory().
std::string default_config_path(const std::string& relative);

}  // namespace hx
