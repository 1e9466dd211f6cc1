// What the hx subcommands share: see cli_support.h.
#include "cli_support.h"


namespace hx::cli {

int& exit_code() {
  static int code = 0;
  return code;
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
