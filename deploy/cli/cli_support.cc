// What the hx subcommands share: see cli_support.h.
#include "cli_support.h"

#include <unistd.h>

#include <climits>
#include <cstdlib>

#include "hx/core/security.h"

namespace hx::cli {

int& exit_code() {
  static int code = 0;
  return code;
}

ParticipantOptions DomainOptions::participant(const std::string& name) const {
  ParticipantOptions o;
  o.domain_id = domain_id;
  o.profiles_file = profiles_file;
  o.participant_profile = participant_profile;
  o.observer = true;  // the tools watch every topic
  o.name = name;
  return o;
}

void add_domain_options(CLI::App& app, DomainOptions& options) {
  if (const char* domain = std::getenv("HX_DOMAIN"); domain && *domain) options.domain_id = std::atoi(domain);
  app.add_option("--domain", options.domain_id, "DDS domain id")->capture_default_str()->check(CLI::Range(0, 232));
  app.add_option("--dds-profiles", options.profiles_file,
                 "Fast DDS XML profiles file (default: $HX_DDS_PROFILES or " + default_profiles_file() + ")");
  app.add_option("--dds-participant", options.participant_profile,
                 "Participant profile in that file (default: hx_lab when the file is generated from a lab file, "
                 "else hx_loopback)");
  security::add_security_options(app, "observer");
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
