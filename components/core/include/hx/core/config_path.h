// Where a node finds its default configuration files and its data.
//
//   std::string file = hx::default_config_path("cable/gateway.yaml");
//
// The configuration directory is, in this order:
//   1. $HX_CONFIG_DIR, when set and not empty (a deployment's own files);
//   2. <exe>/../share/hx/config, relative to the running executable: an
//      installed tree (<prefix>/bin/hx_... and <prefix>/share/hx/config, at
//      any prefix, docs/install.md), and the build tree, whose
//      build/share/hx/config is a link to the source tree's config/ made by
//      CMake (so build/bin/hx_... finds the files it always found);
//   3. hx/config under each directory of $XDG_DATA_DIRS (default
//      /usr/local/share:/usr/share): a third-party program built against an
//      installed hx-dev (its executable is not next to hx's share/).
// No binary carries the source or build tree's path (tests/package_test.sh).
#pragma once

#include <string>
#include <vector>

namespace hx {

/// The directory of the running executable (/proc/self/exe), "." if unknown.
std::string executable_directory();

/// <exe>/../share/hx (lexically normal): the installed data of hx (config/,
/// web/, idl/), or the build tree's links to the source's.
std::string share_directory();

/// The configuration directories after $HX_CONFIG_DIR, most specific first.
std::vector<std::string> config_directory_candidates();

/// $HX_CONFIG_DIR when set; else the first candidate that exists; else the
/// first candidate (so that a missing file's message names where it looked).
std::string config_directory();

/// `relative` (e.g. "cable/gateway.yaml") in config_directory().
std::string default_config_path(const std::string& relative);

}  // namespace hx
