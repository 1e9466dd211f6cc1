// What the hx subcommands share: the domain options, the exit code of a
// subcommand, where the executable is, and JSON text. Defined in
// cli_support.cc, so that no subcommand depends on main.cc.
#pragma once

#include <string>

#include "hx/core/config_path.h"  // hx::executable_directory(): where the sibling nodes are
#include "hx/core/domain.h"
#include "hx/core/participant.h"

namespace hx::cli {

/// Options every subcommand that joins the domain shares (hx/core/domain.h).
/// The tools are observers: they watch every topic, and a secure tool's
/// identity is "observer" unless --identity names another.
struct DomainOptions : hx::DomainOptions {
  ParticipantOptions participant(const std::string& name) const {
    return participant_options(*this, name, ParticipantRole::kObserver);
  }
};
/// --domain (default $HX_DOMAIN or 0), --dds-profiles, --dds-participant and the security options.
inline void add_domain_options(CLI::App& app, DomainOptions& options) {
  hx::add_domain_options(app, options, "observer");
}

/// Exit code of a subcommand (CLI11 callbacks cannot return one).
int& exit_code();

/// `s` inside a JSON string: quotes and backslashes escaped, control characters left out.
std::string json_escape(const std::string& s);

}  // namespace hx::cli
