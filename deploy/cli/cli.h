// The hx command: subcommands in the manner of the ros2 CLI (registered by
// main.cc; what they share is in cli_support.h).
#pragma once

#include <CLI/CLI.hpp>

#include "cli_support.h"

namespace hx::cli {

void add_topics_command(CLI::App& app);
void add_echo_command(CLI::App& app);
void add_status_command(CLI::App& app);
void add_frames_command(CLI::App& app);
void add_launch_command(CLI::App& app);
void add_deploy_command(CLI::App& app);
void add_record_command(CLI::App& app);
void add_bridge_command(CLI::App& app);  // runs hx_bridge
void add_info_command(CLI::App& app);
void add_export_command(CLI::App& app);  // recordings as CSV tables
void add_replay_command(CLI::App& app);
void add_replay_control_command(CLI::App& app);
void add_security_command(CLI::App& app);
void add_rewrite_commands(CLI::App& app);  // recover, cut, merge

/// Prints the ComponentStatus table seen within `timeout_s`; returns the
/// number of components (used by `hx status` and `hx launch --status-every`).
int print_status_table(const DomainOptions& domain, double timeout_s, bool json, bool quiet_if_none);

}  // namespace hx::cli
