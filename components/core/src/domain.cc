#include "hx/core/domain.h"

#include <CLI/CLI.hpp>

#include <cstdlib>

#include "hx/core/security.h"

namespace hx {

// Defined here, beside the other domain options, so that security.cc
// compiles no CLI11 (hx/core/command_line.h says why that matters).
namespace security {

void add_security_options(CLI::App& app, const std::string& default_identity) {
  app.add_option_function<std::string>(
      "--security", [](const std::string& dir) { setenv("HX_SECURITY_DIR", dir.c_str(), 1); },
      "DDS Security directory (hx security init; default: $HX_SECURITY_DIR, none: no security)");
  app.add_option_function<std::string>(
      "--identity", [](const std::string& name) { setenv("HX_SECURITY_IDENTITY", name.c_str(), 1); },
      "Identity in that directory (hx security add; default: $HX_SECURITY_IDENTITY, else " + default_identity + ")");
}

}  // namespace security

void add_domain_options(CLI::App& app, DomainOptions& options, const std::string& default_identity) {
  if (const char* domain = std::getenv("HX_DOMAIN"); domain && *domain) options.domain_id = std::atoi(domain);
  app.add_option("--domain", options.domain_id, "DDS domain id (default: $HX_DOMAIN, else 0)")
      ->capture_default_str()
      ->check(CLI::Range(0, 232));
  app.add_option("--dds-profiles", options.profiles_file,
                 "Fast DDS XML profiles file (default: $HX_DDS_PROFILES or " + default_profiles_file() + ")");
  app.add_option("--dds-participant", options.participant_profile,
                 "Participant profile in that file (default: hx_lab when the file is generated from a lab file, "
                 "else hx_loopback)");
  security::add_security_options(app, default_identity);
}

ParticipantOptions participant_options(const DomainOptions& domain, const std::string& name, ParticipantRole role) {
  ParticipantOptions o;
  o.domain_id = domain.domain_id;
  o.profiles_file = domain.profiles_file;
  o.participant_profile = domain.participant_profile;
  o.name = name;
  o.observer = role == ParticipantRole::kObserver;
  return o;
}

}  // namespace hx
