// What the hx subcommands share: the domain options, the exit code of a
// subcommand, where the executable is, and JSON text. Defined in
// cli_support.cc, so that no subcommand depends on main.cc.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "hx/core/participant.h"

namespace hx::cli {

/// Options every subcommand that joins the domain shares.
struct DomainOptions {
  int domain_id = 0;
  std::string profiles_file;
  std::string participant_profile;  // empty: hx_lab_observer, hx_lab or hx_loopback, the first in the file
  ParticipantOptions participant(const std::string& name) const;
};
/// --domain (default $HX_DOMAIN or 0), --dds-profiles, --dds-participant and the security options.
void add_domain_options(CLI::App& app, DomainOptions& options);

/// The directory of the running hx executable (where its sibling nodes are).
std::string executable_directory();

/// Exit code of a subcommand (CLI11 callbacks cannot return one).
int& exit_code();

/// `s` inside a JSON string: quotes and backslashes escaped, control characters left out.
std::string json_escape(const std::string& s);

}  // namespace hx::cli
