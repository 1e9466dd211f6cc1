// The hx command: subcommands in the manner of the ros2 CLI.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "hx/core/domain.h"

namespace hx::cli {

/// Options every subcommand that joins the domain shares (hx/core/domain.h).
/// The tools are observers: they watch every topic, and a secure tool's
/// identity is "observer" unless --identity names another.
struct DomainOptions : hx::DomainOptions {
  ParticipantOptions participant(const std::string& name) const {
    return participant_options(*this, name, ParticipantRole::kObserver);
  }
};
inline void add_domain_options(CLI::App& app, DomainOptions& options) {
  hx::add_domain_options(app, options, "observer");
}

void add_topics_command(CLI::App& app);
void add_echo_command(CLI::App& app);
void add_status_command(CLI::App& app);
void add_frames_command(CLI::App& app);
void add_launch_command(CLI::App& app);
void add_deploy_command(CLI::App& app);
void add_record_command(CLI::App& app);
void add_bridge_command(CLI::App& app);  // runs hx_bridge
void add_info_command(CLI::App& app);
void add_replay_command(CLI::App& app);
void add_replay_control_command(CLI::App& app);
void add_security_command(CLI::App& app);
void add_rewrite_commands(CLI::App& app);  // recover, cut, merge

/// The directory of the running hx executable (where its sibling nodes are).
std::string executable_directory();

/// Prints the ComponentStatus table seen within `timeout_s`; returns the
/// number of components (used by `hx status` and `hx launch --status-every`).
int print_status_table(const DomainOptions& domain, double timeout_s, bool json, bool quiet_if_none);

/// Exit code of a subcommand (CLI11 callbacks cannot return one).
int& exit_code();

}  // namespace hx::cli
