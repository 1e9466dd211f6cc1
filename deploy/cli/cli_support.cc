// What the hx subcommands share: see cli_support.h.
#include "cli_support.h"

#include <unistd.h>

#include <climits>
#include <cstdlib>


namespace hx::cli {

int& exit_code() {
  static int code = 0;
  return code;
}

std::string executable_directory() {
  char path[PATH_MAX] = {0};
  const ssize_t n = readlink("/proc/self/exe", path, sizeof(path) - 1);
  if (n <= 0) return ".";
  const std::string s(path, static_cast<std::size_t>(n));
  return s.substr(0, s.rfind('/'));
}

std::string json_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) out += c;
  }
  return out;
}

}  // namespace hx::cli
