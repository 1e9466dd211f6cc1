// hx — the command-line front end of an hx deployment.
//   hx topics | echo TOPIC | status | launch FILE | deploy profiles|systemd LAB | record | bridge | info FILE | replay FILE
#include <spdlog/spdlog.h>

#include <iostream>

#include "cli.h"
#include "hx/core/stop.h"

int main(int argc, char** argv) {
  CLI::App app{
      "hx — control plane of a haptics lab (Dexmo glove, 8-string platform) on Fast DDS.\n"
      "Every node publishes ComponentStatus on hx/diagnostics/status; these tools join\n"
      "the same domain (default 0, profile hx_loopback: this host only)."};
  app.require_subcommand(1);
  spdlog::set_level(spdlog::level::warn);
  hx::install_stop_handler();
  hx::cli::add_topics_command(app);
  hx::cli::add_echo_command(app);
  hx::cli::add_status_command(app);
  hx::cli::add_frames_command(app);
  hx::cli::add_launch_command(app);
  hx::cli::add_deploy_command(app);
  hx::cli::add_record_command(app);
  hx::cli::add_bridge_command(app);
  hx::cli::add_info_command(app);
  hx::cli::add_export_command(app);
  hx::cli::add_replay_command(app);
  hx::cli::add_replay_control_command(app);
  hx::cli::add_rewrite_commands(app);
  hx::cli::add_security_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "hx: " << e.what() << "\n";
    return 2;
  }
  return hx::cli::exit_code();
}
