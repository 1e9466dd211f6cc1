#include "hx/core/config_path.h"

#include <cstdlib>
#include <filesystem>

#ifndef HX_SOURCE_CONFIG_DIR
#error "HX_SOURCE_CONFIG_DIR: the source tree's config/ (a compile definition of hx_core_util)"
#endif

namespace hx {

std::vector<std::string> config_directory_candidates() { return {HX_SOURCE_CONFIG_DIR}; }

std::string config_directory() {
  if (const char* env = std::getenv("HX_CONFIG_DIR"); env && *env) return env;
  const std::vector<std::string> candidates = config_directory_candidates();
  std::error_code ec;
  for (const std::string& dir : candidates)
    if (std::filesystem::is_directory(dir, ec)) return dir;
  return candidates.back();
}

std::string default_config_path(const std::string& relative) { return config_directory() + "/" + relative; }

}  // namespace hx
