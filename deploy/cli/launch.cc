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

struct NodeSpec {
  std::string name;
  std::string command;
  std::vector<std::string> args;
  bool required = true;
  double start_delay_s = 0.0;
  pid_t pid = -1;
  bool exited = false;
};

std::string self_directory() {
  char path[PATH_MAX] = {0};
  const ssize_t n = readlink("/proc/self/exe", path, sizeof(path) - 1);
  if (n <= 0) return ".";
  std::string s(path, static_cast<std::size_t>(n));
  return s.substr(0, s.rfind('/'));
}

std::string resolve_command(const std::string& command) {
  if (command.find('/') != std::string::npos) return command;
  const std::string sibling = self_directory() + "/" + command;
  if (access(sibling.c_str(), X_OK) == 0) return sibling;
  return command;  // execvp searches PATH
}

std::vector<NodeSpec> load_deployment(const std::string& file, std::string& name, std::string& working_directory) {
  const ConfigNode root = load_config(file);
  root.expect_only_keys({"name", "description", "working_directory", "nodes"});
  name = root.get_or<std::string>("name", file);
  // Relative to the deployment file; the nodes' relative paths start there.
  working_directory = root.get_or<std::string>("working_directory", ".");
  if (working_directory[0] != '/') {
    const std::size_t slash = file.rfind('/');
    working_directory = (slash == std::string::npos ? std::string(".") : file.substr(0, slash)) + "/" + working_directory;
  }
  if (access(working_directory.c_str(), X_OK) != 0)
    root.child("working_directory").fail("no directory '" + working_directory + "'");
  const ConfigNode nodes = root.child("nodes");
  if (!nodes.is_sequence() || nodes.size() == 0) nodes.fail("expected a non-empty list of nodes");
  std::vector<NodeSpec> out;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const ConfigNode n = nodes[i];
    n.expect_only_keys({"name", "command", "args", "required", "start_delay_s"});
    NodeSpec spec;
    spec.name = n.get<std::string>("name");
    spec.command = n.get<std::string>("command");
    if (auto args = n.optional_child("args")) {
      if (!args->is_sequence()) args->fail("expected a list of arguments");
      for (std::size_t a = 0; a < args->size(); ++a) spec.args.push_back((*args)[a].as<std::string>());
    }
    spec.required = n.get_or<bool>("required", true);
    spec.start_delay_s = n.get_in_range_or<double>("start_delay_s", 0.0, 60.0, 0.0);
    for (const NodeSpec& other : out)
      if (other.name == spec.name) n.child("name").fail("duplicate node name '" + spec.name + "'");
    const std::string resolved = resolve_command(spec.command);
    if (resolved.find('/') != std::string::npos && access(resolved.c_str(), X_OK) != 0)
      n.child("command").fail("no executable '" + spec.command + "' (looked in " + self_directory() + ")");
    out.push_back(std::move(spec));
  }
  return out;
}

pid_t start_node(NodeSpec& spec, const LaunchOptions& options, const std::string& working_directory) {
  const std::string path = resolve_command(spec.command);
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
  std::string deployment, working_directory;
  std::vector<NodeSpec> nodes = load_deployment(options.file, deployment, working_directory);
  if (!options.record_dir.empty()) {
    // First to start and last to stop, so that it sees every sample.
    NodeSpec recorder;
    recorder.name = "recorder";
    recorder.command = "hx_recorder";
    recorder.args = {"--name", "recorder", "--output-dir", options.record_dir};
    recorder.required = false;
    nodes.insert(nodes.begin(), recorder);
  }
  spdlog::set_level(spdlog::level::info);
  spdlog::info("hx launch: deployment '{}' with {} nodes on domain {}", deployment, nodes.size(),
               options.domain.domain_id);
  int exit_status = 0;
  const int64_t start = monotonic_ns();
  for (NodeSpec& n : nodes) {
    if (n.start_delay_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(n.start_delay_s));
    if (stop_flag().load()) break;
    n.pid = start_node(n, options, working_directory);
    spdlog::info("hx launch: started {} (pid {})", n.name, n.pid);
  }
  int64_t next_status = start + static_cast<int64_t>(options.status_every_s * 1e9);
  while (!stop_flag().load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    for (NodeSpec& n : nodes) {
      if (n.pid <= 0 || n.exited) continue;
      int status = 0;
      if (waitpid(n.pid, &status, WNOHANG) == n.pid) {
        n.exited = true;
        const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        if (n.required) {
          spdlog::error("hx launch: required node {} exited with status {}; stopping the deployment", n.name, code);
          exit_status = code == 0 ? 1 : code;
          request_stop();
        } else {
          spdlog::warn("hx launch: node {} exited with status {}", n.name, code);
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
  for (NodeSpec& n : nodes) {
    while (n.pid > 0 && !n.exited) {
      int status = 0;
      if (waitpid(n.pid, &status, WNOHANG) == n.pid) {
        n.exited = true;
        const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        if (code != 0) spdlog::warn("hx launch: {} stopped with status {}", n.name, code);
        break;
      }
      if (monotonic_ns() > kill_at) {
        spdlog::warn("hx launch: {} did not stop within 3 s; killing it", n.name);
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
