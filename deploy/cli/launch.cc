// hx launch FILE: starts the nodes of a deployment (YAML), supervises them,
// and stops them all on Ctrl-C, SIGTERM, --duration, or when a required
// node exits. See config/deploy/*.yaml.
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <thread>
#include <vector>

#include "cli.h"
#include "hx/core/clock.h"
#include "hx/core/config.h"
#include "hx/core/stop.h"
#include "hx/launch/deployment.h"

namespace hx::cli {

namespace {

struct LaunchOptions {
  DomainOptions domain;
  std::string file;
  double duration_s = 0.0;
  double status_every_s = 0.0;
  std::string record_dir;
  std::vector<std::string> extra_args;
};

/// A node of the deployment and its process.
struct RunningNode {
  launch::NodeSpec spec;
  pid_t pid = -1;
  bool exited = false;
};

pid_t start_node(const launch::NodeSpec& spec, const LaunchOptions& options, const std::string& working_directory) {
  const std::string path = launch::resolve_command(spec.command, executable_directory());
  std::vector<std::string> argv_text = {path};
  argv_text.insert(argv_text.end(), spec.args.begin(), spec.args.end());
  argv_text.insert(argv_text.end(), options.extra_args.begin(), options.extra_args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(working_directory.c_str()) != 0) {
      std::fprintf(stderr, "hx launch: cannot enter %s: %s\n", working_directory.c_str(), std::strerror(errno));
      _exit(126);
    }
    setenv("HX_DOMAIN", std::to_string(options.domain.domain_id).c_str(), 1);
    if (!options.domain.profiles_file.empty()) setenv("HX_DDS_PROFILES", options.domain.profiles_file.c_str(), 1);
    execvp(argv[0], argv.data());
    std::fprintf(stderr, "hx launch: cannot start %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  return pid;
}

int run_launch(const LaunchOptions& options) {
  const launch::Deployment loaded = launch::load_deployment(options.file, executable_directory());
  const std::string& deployment = loaded.name;
  const std::string& working_directory = loaded.working_directory;
  std::vector<RunningNode> nodes;
  if (!options.record_dir.empty()) {
    // First to start and last to stop, so that it sees every sample.
    launch::NodeSpec recorder;
    recorder.name = "recorder";
    recorder.command = "hx_recorder";
    recorder.args = {"--name", "recorder", "--output-dir", options.record_dir};
    recorder.required = false;
    nodes.push_back({recorder});
  }
  for (const launch::NodeSpec& spec : loaded.nodes) nodes.push_back({spec});
  spdlog::set_level(spdlog::level::info);
  spdlog::info("hx launch: deployment '{}' with {} nodes on domain {}", deployment, nodes.size(),
               options.domain.domain_id);
  int exit_status = 0;
  const int64_t start = monotonic_ns();
  for (RunningNode& n : nodes) {
    if (n.spec.start_delay_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(n.spec.start_delay_s));
    if (stop_flag().load()) break;
    n.pid = start_node(n.spec, options, working_directory);
    spdlog::info("hx launch: started {} (pid {})", n.spec.name, n.pid);
  }
  int64_t next_status = start + static_cast<int64_t>(options.status_every_s * 1e9);
  while (!stop_flag().load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    for (RunningNode& n : nodes) {
      if (n.pid <= 0 || n.exited) continue;
      int status = 0;
      if (waitpid(n.pid, &status, WNOHANG) == n.pid) {
        n.exited = true;
        const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        if (n.spec.required) {
          spdlog::error("hx launch: required node {} exited with status {}; stopping the deployment", n.spec.name, code);
          exit_status = code == 0 ? 1 : code;
          request_stop();
        } else {
          spdlog::warn("hx launch: node {} exited with status {}", n.spec.name, code);
        }
      }
    }
    const int64_t now = monotonic_ns();
    if (options.duration_s > 0 && now - start > static_cast<int64_t>(options.duration_s * 1e9)) break;
    if (options.status_every_s > 0 && now >= next_status) {
      print_status_table(options.domain, 1.2, false, false);
      next_status = monotonic_ns() + static_cast<int64_t>(options.status_every_s * 1e9);
    }
  }
  // Stop in reverse start order: SIGTERM, then SIGKILL after 3 s.
  for (auto it = nodes.rbegin(); it != nodes.rend(); ++it)
    if (it->pid > 0 && !it->exited) kill(it->pid, SIGTERM);
  const int64_t kill_at = monotonic_ns() + 3'000'000'000;
  for (RunningNode& n : nodes) {
    while (n.pid > 0 && !n.exited) {
      int status = 0;
      if (waitpid(n.pid, &status, WNOHANG) == n.pid) {
        n.exited = true;
        const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        if (code != 0) spdlog::warn("hx launch: {} stopped with status {}", n.spec.name, code);
        break;
      }
      if (monotonic_ns() > kill_at) {
        spdlog::warn("hx launch: {} did not stop within 3 s; killing it", n.spec.name);
        kill(n.pid, SIGKILL);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  spdlog::info("hx launch: deployment '{}' stopped", deployment);
  return exit_status;
}

}  // namespace

void add_launch_command(CLI::App& app) {
  auto options = std::make_shared<LaunchOptions>();
  CLI::App* cmd = app.add_subcommand("launch", "Start and supervise the nodes of a deployment file (config/deploy/*.yaml)");
  add_domain_options(*cmd, options->domain);
  cmd->add_option("file", options->file, "Deployment YAML")->required()->check(CLI::ExistingFile);
  cmd->add_option("--duration", options->duration_s, "Stop after this many seconds (0: until Ctrl-C)")
      ->capture_default_str();
  cmd->add_option("--status-every", options->status_every_s, "Print the `hx status` table every S seconds (0: never)")
      ->capture_default_str();
  cmd->add_option("--record", options->record_dir,
                  "Also record every topic into DIR/hx-YYYYmmdd-HHMMSS.mcap (hx_recorder; see hx info)");
  cmd->add_option("--node-arg", options->extra_args, "Extra argument appended to every node's command line");
  cmd->callback([options] { exit_code() = run_launch(*options); });
}

}  // namespace hx::cli
