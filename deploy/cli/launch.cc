// hx launch FILE [--host NAME]: starts the nodes of a deployment (YAML) and
// supervises them: a node whose process ends is restarted by its policy
// (restart: on-failure by default, within 1 s, giving up after max_restarts
// within restart_window_s); the deployment stops on Ctrl-C, SIGTERM,
// --duration, or when a node marked stop_on_exit stops for good. A lab file
// (with hosts) starts the part of one host, on DDS profiles generated for it.
// See config/deploy/*.yaml, docs/architecture.md ("Launch and supervision")
// and docs/deployment.md.
#include <ifaddrs.h>
#include <netinet/in.h>
#include <arpa/inet.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>
#include <vector>

#include "cli.h"
#include "hx/core/clock.h"
#include "hx/core/config.h"
#include "hx/core/driver_health.h"
#include "hx/core/security.h"
#include "hx/core/stop.h"
#include "hx/launch/deployment.h"
#include "hx/launch/lab_profiles.h"

namespace hx::cli {

namespace {

static_assert(launch::kDriverFaultExit == hx::kDriverFaultExit, "one exit status for a driver fault");

struct LaunchOptions {
  DomainOptions domain;
  std::string file;
  std::string host;           // a lab file's host (empty: found from this machine's addresses)
  std::string profiles_out;   // where the host's generated profiles go
  double duration_s = 0.0;
  double status_every_s = 0.0;
  std::string record_dir;
  std::vector<std::string> extra_args;
};

/// A node of the deployment, its process and its restart history.
struct RunningNode {
  explicit RunningNode(launch::NodeSpec s) : spec(std::move(s)), tracker(spec.restart) {}
  launch::NodeSpec spec;
  launch::RestartTracker tracker;
  std::string identity;      // its DDS Security identity when the deployment is secure
  pid_t pid = -1;            // > 0 while a process runs
  bool gave_up = false;      // ... because it was restarted too often
  int64_t restart_at_ns = 0;  // > 0: start it again then
  int64_t ended_ns = 0;       // when its last process ended
  int driver_faults = 0;      // its processes that ended on a driver fault (exit 75)
};

pid_t start_node(const launch::NodeSpec& spec, const LaunchOptions& options, const std::string& working_directory,
                 int restarts, const std::string& identity, int driver_faults = 0) {
  const std::string path = launch::resolve_command(spec.command, executable_directory());
  std::vector<std::string> argv_text = {path};
  argv_text.insert(argv_text.end(), spec.args.begin(), spec.args.end());
  // The host's server profile: its transports (lab_profiles.h). -b: the
  // server keeps its discovery database in a file (next to the profiles)
  // and reloads it when restarted, so that its clients need not announce
  // themselves again.
  std::string directory = working_directory;
  if (spec.discovery_server && !options.domain.profiles_file.empty()) {
    argv_text.insert(argv_text.end(), {"-x", "hx_lab_server@" + options.domain.profiles_file, "-b"});
    directory = options.domain.profiles_file.substr(0, options.domain.profiles_file.rfind('/') + 1);
  }
  if (!spec.discovery_server)
    argv_text.insert(argv_text.end(), options.extra_args.begin(), options.extra_args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t supervisor = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    // A node does not outlive its supervisor: killed with -9, hx launch
    // leaves no unsupervised nodes behind (a restarted supervisor would
    // start a second copy of each). Its stop signal: the node stops as on
    // Ctrl-C, a gateway through its safe state.
    // The stop signals as the node will have them after exec: this process's
    // copy of hx launch's handler would only set a flag, and a parent-death
    // signal arriving before exec was lost that way (1 start in 40 outlived a
    // supervisor killed at once: supervisor_test).
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    std::signal(spec.stop_signal, SIG_DFL);
    prctl(PR_SET_PDEATHSIG, spec.stop_signal);
    if (getppid() != supervisor) _exit(1);  // it died before prctl
    if (chdir(directory.c_str()) != 0) {
      std::fprintf(stderr, "hx launch: cannot enter %s: %s\n", directory.c_str(), std::strerror(errno));
      _exit(126);
    }
    setenv("HX_DOMAIN", std::to_string(options.domain.domain_id).c_str(), 1);
    if (spec.discovery_server) {
      // Fast DDS's own defaults: the hx profiles are for participants, and
      // a server that loaded one as its default would be a client.
      unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
      unsetenv("HX_DDS_PROFILES");
    } else if (!options.domain.profiles_file.empty()) {
      setenv("HX_DDS_PROFILES", options.domain.profiles_file.c_str(), 1);
      // Any other Fast DDS participant the node's process creates, too.
      setenv("FASTRTPS_DEFAULT_PROFILES_FILE", options.domain.profiles_file.c_str(), 1);
    }
    // DDS Security: the node's own identity (check_identities), never the
    // one this process may have been given for its own participant.
    if (spec.discovery_server || identity.empty()) unsetenv("HX_SECURITY_IDENTITY");
    else setenv("HX_SECURITY_IDENTITY", identity.c_str(), 1);
    if (spec.discovery_server) unsetenv("HX_SECURITY_DIR");
    // The node reports it in its ComponentStatus ("restarts", in hx status).
    if (restarts > 0) setenv("HX_RESTARTS", std::to_string(restarts).c_str(), 1);
    // ... and the driver faults of the processes before it ("driver_faults").
    if (driver_faults > 0) setenv("HX_DRIVER_FAULTS", std::to_string(driver_faults).c_str(), 1);
    execvp(argv[0], argv.data());
    std::fprintf(stderr, "hx launch: cannot start %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  return pid;
}

launch::ProcessEnd process_end(int status) {
  launch::ProcessEnd end;
  end.signaled = WIFSIGNALED(status);
  end.code = end.signaled ? WTERMSIG(status) : WEXITSTATUS(status);
  return end;
}

/// The IPv4 addresses of this machine's interfaces.
std::vector<std::string> local_addresses() {
  std::vector<std::string> out;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return out;
  for (ifaddrs* a = list; a; a = a->ifa_next) {
    if (!a->ifa_addr || a->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN] = {0};
    inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(a->ifa_addr)->sin_addr, text, sizeof(text));
    out.emplace_back(text);
  }
  freeifaddrs(list);
  return out;
}

/// The lab host this machine is: --host, else the one whose address is on a
/// local interface.
std::string choose_host(const launch::Deployment& lab, const std::string& wanted) {
  std::string names;
  for (const launch::LabHost& h : lab.hosts) names += (names.empty() ? "" : ", ") + h.name;
  const std::vector<std::string> mine = local_addresses();
  std::string addresses;
  for (const std::string& a : mine) addresses += (addresses.empty() ? "" : ", ") + a;
  if (!wanted.empty()) {
    // The profiles bind UDP to the host's address: on another machine the
    // nodes would reach nobody (or the wrong network).
    const std::string& address = lab.host(wanted).address;  // throws, naming the hosts
    for (const std::string& a : mine)
      if (a == address) return wanted;
    throw ConfigError(lab.file + ": host '" + wanted + "' has the address " + address +
                      ", which is not on this machine (" + addresses +
                      "): start it on that host, or correct its address in the lab file");
  }
  std::vector<std::string> matches;
  for (const launch::LabHost& h : lab.hosts)
    for (const std::string& a : mine)
      if (a == h.address) matches.push_back(h.name);
  if (matches.size() == 1) return matches[0];
  throw ConfigError(lab.file + " is a lab file (hosts: " + names + "): give --host NAME; " +
                    (matches.empty() ? "no host's address is on this machine (" + addresses + ")"
                                     : "several hosts' addresses are on this machine"));
}

/// Writes the host's generated profiles to `out` (default
/// $XDG_RUNTIME_DIR/hx/ or /tmp/hx-UID/LAB-HOST.xml); returns the path.
std::string write_host_profiles(const launch::Deployment& lab, const std::string& host, std::string out,
                                const std::string& base) {
  const std::string xml = launch::lab_profiles_xml(lab, host, base);
  if (out.empty()) {
    const char* runtime = std::getenv("XDG_RUNTIME_DIR");
    std::string dir = runtime && *runtime ? std::string(runtime) + "/hx" : "/tmp/hx-" + std::to_string(getuid());
    mkdir(dir.c_str(), 0700);
    out = dir + "/" + lab.name + "-" + host + ".xml";
  }
  const std::string partial = out + ".new";
  {
    std::ofstream f(partial);
    f << xml;
    if (!f) throw std::runtime_error("cannot write the DDS profiles to " + partial + ": " + std::strerror(errno));
  }
  if (std::rename(partial.c_str(), out.c_str()) != 0)
    throw std::runtime_error("cannot write the DDS profiles to " + out + ": " + std::strerror(errno));
  return out;
}

/// The value after `flag` in `args`, or "".
std::string argument_of(const std::vector<std::string>& args, const std::string& flag) {
  for (std::size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == flag) return args[i + 1];
  return "";
}

/// DDS Security for the deployment (docs/security.md): the file's
/// `security: {directory: DIR}` or --security / $HX_SECURITY_DIR, not two
/// different ones; refused with discovery servers (Fast DDS 2.9 aborts).
/// Returns the absolute directory ("" without security) and exports it for
/// the nodes, which start in the working directory.
std::string security_directory(const launch::Deployment& lab) {
  namespace fs = std::filesystem;
  const char* given = std::getenv("HX_SECURITY_DIR");
  std::string dir = lab.security_directory;
  if (given && *given) {
    if (!dir.empty() && fs::weakly_canonical(given) != fs::weakly_canonical(dir))
      throw ConfigError(lab.file + ": its security directory " + dir + " is not the one of --security or " +
                        "$HX_SECURITY_DIR (" + given + "): give one of them");
    if (dir.empty()) dir = given;
  }
  if (dir.empty()) return "";
  if (lab.discovery.mode == launch::DiscoveryMode::server)
    throw ConfigError(lab.file + ": DDS Security with discovery: mode: server aborts inside Fast DDS 2.9 (fixed "
                      "upstream in 2.10); a secure lab uses mode: simple (unicast initial peers)");
  if (!fs::is_directory(dir))
    throw ConfigError(lab.file + ": no security directory " + dir + " (make it: hx security init " + dir + ")");
  dir = fs::absolute(dir).lexically_normal().string();
  setenv("HX_SECURITY_DIR", dir.c_str(), 1);
  return dir;
}

/// Every node's identity (--identity, else --name, else its name in the
/// file), checked before any node starts: a missing or expired certificate,
/// or a domain the directory does not name, is one clear error, not a node
/// failing on its own.
void check_identities(const std::string& dir, int domain_id, std::vector<RunningNode>& nodes) {
  int checked = 0;
  for (RunningNode& n : nodes) {
    if (n.spec.discovery_server) continue;
    ++checked;
    n.identity = argument_of(n.spec.args, "--identity");
    if (n.identity.empty()) n.identity = argument_of(n.spec.args, "--name");
    if (n.identity.empty()) n.identity = n.spec.name;
    const security::Files files = security::files_for(dir, n.identity);
    security::check(files);
    security::check_domain(files, domain_id);
  }
  spdlog::info("hx launch: DDS Security on ({}): {} identities checked", dir, checked);
}

/// ", devices: gloves right,left; platforms a,b" (empty without devices).
std::string devices_text(const launch::Deployment& lab) {
  if (lab.devices.empty()) return "";
  std::string text;
  for (const launch::DeviceKind kind : {launch::DeviceKind::glove, launch::DeviceKind::platform}) {
    const std::string list = lab.device_list(kind);
    if (!list.empty()) text += (text.empty() ? "" : "; ") + std::string(launch::to_string(kind)) + "s " + list;
  }
  return ", devices: " + text;
}

int run_launch(LaunchOptions options) {
  const launch::Deployment loaded = launch::load_deployment(options.file, executable_directory());
  const std::string& deployment = loaded.name;
  const std::string& working_directory = loaded.working_directory;
  spdlog::set_level(spdlog::level::info);
  const std::string secure_dir = security_directory(loaded);
  std::string host;
  if (loaded.is_lab()) {
    host = choose_host(loaded, options.host);
    const std::string base = options.domain.profiles_file.empty() ? default_profiles_file() : options.domain.profiles_file;
    options.domain.profiles_file = write_host_profiles(loaded, host, options.profiles_out, base);
    spdlog::info("hx launch: host '{}' ({}) of lab '{}', {} discovery; DDS profiles {} (tools on this host: "
                 "export HX_DDS_PROFILES={})",
                 host, loaded.host(host).address, deployment, launch::to_string(loaded.discovery.mode),
                 options.domain.profiles_file, options.domain.profiles_file);
    bool server_here = false;
    for (const std::string& s : loaded.discovery.servers) server_here = server_here || s == host;
    spdlog::info("hx launch: this host receives {}{} (docs/deployment.md, \"Firewall\")",
                 launch::rtps_ports_text(options.domain.domain_id, 8),
                 server_here ? ", and UDP " + std::to_string(loaded.discovery.port) + " (its discovery server)" : "");
  } else if (!options.host.empty()) {
    throw ConfigError(options.file + ": --host " + options.host +
                      " needs a lab file (with 'hosts'); this one runs on one machine");
  }
  std::vector<RunningNode> nodes;
  const std::vector<launch::NodeSpec> mine = loaded.nodes_on(host);
  // Discovery servers first: the nodes announce themselves to them.
  for (const launch::NodeSpec& spec : mine)
    if (spec.discovery_server) nodes.emplace_back(spec);
  if (!options.record_dir.empty()) {
    // First to start and last to stop, so that it sees every sample.
    launch::NodeSpec recorder;
    recorder.name = "recorder";
    recorder.command = "hx_recorder";
    recorder.args = {"--name",     host.empty() ? "recorder" : "recorder_" + host,
                     "--identity", "recorder",  // its grant, when the lab is secure
                     // Where the user is, not the deployment's working_directory.
                     "--output-dir", std::filesystem::absolute(options.record_dir).string()};
    recorder.host = host;
    nodes.emplace_back(recorder);
  }
  for (const launch::NodeSpec& spec : mine)
    if (!spec.discovery_server) nodes.emplace_back(spec);
  if (!secure_dir.empty()) check_identities(secure_dir, options.domain.domain_id, nodes);
  if (nodes.empty()) {
    spdlog::warn("hx launch: host '{}' runs no node of lab '{}' (nothing to supervise until stopped)", host,
                 deployment);
  }
  spdlog::info("hx launch: deployment '{}' with {} nodes on domain {}{}", deployment, nodes.size(),
               options.domain.domain_id, devices_text(loaded));
  int exit_status = 0;
  const int64_t start = monotonic_ns();
  for (RunningNode& n : nodes) {
    if (n.spec.start_delay_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(n.spec.start_delay_s));
    if (stop_flag().load()) break;
    n.pid = start_node(n.spec, options, working_directory, 0, n.identity);
    spdlog::info("hx launch: started {} (pid {}){}", n.spec.name, n.pid,
                 n.spec.device.empty() ? "" : " for device " + n.spec.device);
  }
  int64_t next_status = start + static_cast<int64_t>(options.status_every_s * 1e9);
  while (!stop_flag().load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    for (RunningNode& n : nodes) {
      const int64_t now = monotonic_ns();
      if (n.restart_at_ns > 0 && now >= n.restart_at_ns) {
        n.restart_at_ns = 0;
        n.pid = start_node(n.spec, options, working_directory, n.tracker.restarts(), n.identity, n.driver_faults);
        spdlog::warn("hx launch: restarted {} (pid {}, restart {}, {:.0f} ms after it ended)", n.spec.name, n.pid,
                     n.tracker.restarts(), 1e-6 * static_cast<double>(monotonic_ns() - n.ended_ns));
        continue;
      }
      if (n.pid <= 0) continue;
      int status = 0;
      if (waitpid(n.pid, &status, WNOHANG) != n.pid) continue;
      n.pid = -1;
      n.ended_ns = now;
      const launch::ProcessEnd end = process_end(status);
      if (!end.signaled && end.code == launch::kDriverFaultExit) ++n.driver_faults;
      const launch::RestartDecision d = n.tracker.on_end(end, 1e-9 * static_cast<double>(now));
      if (d.restart) {
        spdlog::warn("hx launch: {} ended ({}); restarting it in {:.0f} ms ({} of at most {} within {:.0f} s)",
                     n.spec.name, launch::describe(end), 1e3 * d.delay_s, n.tracker.restarts(),
                     n.spec.restart.max_restarts, n.spec.restart.window_s);
        n.restart_at_ns = now + static_cast<int64_t>(d.delay_s * 1e9);
        continue;
      }
      n.gave_up = d.gave_up;
      const bool failed = end.signaled || end.code != 0;
      if (n.spec.stop_on_exit) {
        spdlog::error("hx launch: {} ended ({}), not restarted: {}; it is marked stop_on_exit, stopping the deployment",
                      n.spec.name, launch::describe(end), d.reason);
        exit_status = failed ? (end.signaled ? 128 + end.code : end.code) : 1;
        request_stop();
      } else if (failed) {
        spdlog::error("hx launch: {} ended ({}), not restarted: {}; the other nodes go on", n.spec.name,
                      launch::describe(end), d.reason);
      } else {
        spdlog::info("hx launch: {} finished ({})", n.spec.name, d.reason);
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
    if (it->pid > 0) kill(it->pid, it->spec.stop_signal);
  const int64_t kill_at = monotonic_ns() + 3'000'000'000;
  for (RunningNode& n : nodes) {
    while (n.pid > 0) {
      int status = 0;
      if (waitpid(n.pid, &status, WNOHANG) == n.pid) {
        n.pid = -1;
        const launch::ProcessEnd end = process_end(status);
        if (end.signaled || end.code != 0) spdlog::warn("hx launch: {} stopped ({})", n.spec.name, launch::describe(end));
        break;
      }
      if (monotonic_ns() > kill_at) {
        spdlog::warn("hx launch: {} did not stop within 3 s; killing it", n.spec.name);
        kill(n.pid, SIGKILL);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  std::string given_up;
  for (const RunningNode& n : nodes)
    if (n.gave_up) given_up += (given_up.empty() ? "" : ", ") + n.spec.name;
  if (!given_up.empty()) {
    spdlog::error("hx launch: deployment '{}' stopped; given up after too many restarts: {}", deployment, given_up);
    return exit_status != 0 ? exit_status : 1;
  }
  spdlog::info("hx launch: deployment '{}' stopped", deployment);
  return exit_status;
}

}  // namespace

void add_launch_command(CLI::App& app) {
  auto options = std::make_shared<LaunchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "launch",
      "Start and supervise the nodes of a deployment file (config/deploy/*.yaml): a node that ends is restarted by "
      "its policy (restart: on-failure by default); stops on Ctrl-C, SIGTERM, --duration or a stop_on_exit node");
  add_domain_options(*cmd, options->domain);
  cmd->add_option("file", options->file, "Deployment or lab YAML")->required()->check(CLI::ExistingFile);
  cmd->add_option("--host", options->host,
                  "The lab file's host to start (default: the host whose address is on this machine)");
  cmd->add_option("--profiles-out", options->profiles_out,
                  "Where the host's generated DDS profiles go (default: $XDG_RUNTIME_DIR/hx/LAB-HOST.xml, else "
                  "/tmp/hx-UID/)");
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
