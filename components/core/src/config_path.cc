#include "hx/core/config_path.h"

#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace hx {

std::string executable_directory() {
  char path[PATH_MAX] = {0};
  const ssize_t n = readlink("/proc/self/exe", path, sizeof(path) - 1);
  if (n <= 0) return ".";
  return std::filesystem::path(std::string(path, static_cast<std::size_t>(n))).parent_path().string();
}

std::string share_directory() {
  return (std::filesystem::path(executable_directory()) / ".." / "share" / "hx").lexically_normal().string();
}

std::vector<std::string> config_directory_candidates() {
  std::vector<std::string> candidates{share_directory() + "/config"};
  const char* xdg = std::getenv("XDG_DATA_DIRS");
  std::istringstream dirs(xdg && *xdg ? xdg : "/usr/local/share:/usr/share");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty()) candidates.push_back((std::filesystem::path(dir) / "hx" / "config").lexically_normal().string());
  return candidates;
}

std::string config_directory() {
  if (const char* env = std::getenv("HX_CONFIG_DIR"); env && *env) return env;
  const std::vector<std::string> candidates = config_directory_candidates();
  std::error_code ec;
  for (const std::string& dir : candidates)
    if (std::filesystem::is_directory(dir, ec)) return dir;
  return candidates.front();
}

std::string default_config_path(const std::string& relative) { return config_directory() + "/" + relative; }

}  // namespace hx
