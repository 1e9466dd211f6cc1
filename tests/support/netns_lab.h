// Lab hosts as network namespaces, for the tests across hosts (ctest -L
// multihost: multihost_test, two_people_test). One namespace per host on a
// bridge of its own (in one more namespace, "switch"), each host's address
// from its lab file on its end of a veth pair; nothing touches a real
// interface, the addresses exist only inside the namespaces. Each host's
// `hx launch` runs with its own /dev/shm, host name and machine id, as a
// separate machine would. Needs root (ip netns).
//
// The namespaces are removed in every case: by the destructor, and, when the
// test process dies without it (a crash, ctest's timeout kill), by a guard
// process of its own session that waits for the test's end of a pipe to close.
#pragma once

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "support/child_process.h"

namespace hx::test {

/// A shell command's exit code (-1 when it did not exit).
inline int sh(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The namespaces `PREFIX-HOST` of the hosts (name, address) on a bridge.
class NetLab {
 public:
  using Hosts = std::vector<std::pair<std::string, std::string>>;

  /// `prefix` names the namespaces and veths (a few letters: a veth name is
  /// at most 15 characters); each test of its own.
  NetLab(std::string prefix, Hosts hosts) : prefix_(std::move(prefix)), hosts_(std::move(hosts)) {
    sh(removal());  // leftovers of an interrupted run
    start_guard();
    const std::string sw = ns_of("switch");
    ok_ = guard_ > 0 && sh("ip netns add " + sw + " && ip -n " + sw + " link add br0 type bridge && ip -n " + sw +
                           " link set br0 up") == 0;
    for (std::size_t i = 0; ok_ && i < hosts_.size(); ++i) {
      const std::string ns = ns_of(hosts_[i].first);
      const std::string veth = prefix_ + std::to_string(i + 1);
      ok_ = sh("ip netns add " + ns + " && ip link add " + veth + " type veth peer name " + veth + "s" +
               " && ip link set " + veth + " netns " + ns + " && ip link set " + veth + "s netns " + sw +
               " && ip -n " + sw + " link set " + veth + "s master br0 up" + " && ip -n " + ns +
               " link set lo up && ip -n " + ns + " addr add " + hosts_[i].second + "/24 dev " + veth +
               " && ip -n " + ns + " link set " + veth + " up") == 0;
    }
  }
  /// The guard removes the namespaces (and kills what still runs in them)
  /// once its pipe closes; waited for, so that the next test's namespaces
  /// of the same names are never its.
  ~NetLab() {
    if (guard_ <= 0) return;
    close(guard_pipe_);
    waitpid(guard_, nullptr, 0);
  }
  NetLab(const NetLab&) = delete;
  NetLab& operator=(const NetLab&) = delete;

  bool ok() const { return ok_; }
  std::string ns_of(const std::string& host) const { return prefix_ + "-" + host; }
  std::string address(const std::string& host) const {
    for (const auto& [name, a] : hosts_)
      if (name == host) return a;
    return "";
  }
  /// Cuts (or heals) every packet between two hosts: a blackhole route on each side.
  /// Returns whether both routes changed.
  bool cut(const std::string& a, const std::string& b, bool on) const {
    const char* verb = on ? "add" : "del";
    const bool one = sh("ip -n " + ns_of(a) + " route " + verb + " blackhole " + address(b) + "/32") == 0;
    const bool other = sh("ip -n " + ns_of(b) + " route " + verb + " blackhole " + address(a) + "/32") == 0;
    return one && other;
  }

  /// The host's UDP counters (/proc/net/snmp: InDatagrams, RcvbufErrors, ...), as "Name value" pairs.
  std::string udp_counters(const std::string& host) const {
    const std::string snmp = run_capture("ip netns exec " + ns_of(host) + " cat /proc/net/snmp");
    std::istringstream lines(snmp);
    std::string names, values, line;
    while (std::getline(lines, line))
      if (line.rfind("Udp:", 0) == 0) (names.empty() ? names : values) = line;
    std::istringstream n(names), v(values);
    std::string out, name, value;
    n >> name;
    v >> value;
    while (n >> name && v >> value) out += (out.empty() ? "" : ", ") + name + " " + value;
    return out;
  }

  /// `hx launch LAB --host HOST` inside the host's namespace, with a private
  /// /dev/shm, host name and machine id (what a separate machine has); its
  /// log in dir/HOST.log, its profiles in dir/HOST.xml.
  std::unique_ptr<ChildProcess> launch_host(const std::string& host, const std::string& lab, const std::string& dir,
                                            int domain, int duration_s) const {
    // Fast DDS derives the host part of a participant's GUID from the
    // machine id, and uses data-sharing with peers of the same host id.
    char machine_id[33];
    std::snprintf(machine_id, sizeof(machine_id), "%032x", static_cast<unsigned>(std::hash<std::string>{}(host)));
    std::ofstream(dir + "/" + host + ".machine-id") << machine_id << "\n";
    const std::string command = "hostname " + host + " && mount -t tmpfs -o size=1g tmpfs /dev/shm && mount --bind " +
                                dir + "/" + host + ".machine-id /etc/machine-id && exec " + binary_dir() +
                                "/hx launch " + lab + " --host " + host + " --domain " + std::to_string(domain) +
                                " --duration " + std::to_string(duration_s) + " --profiles-out " + dir + "/" + host +
                                ".xml";
    return std::make_unique<ChildProcess>(
        "/usr/sbin/ip",
        std::vector<std::string>{"netns", "exec", ns_of(host), "unshare", "-m", "-u", "--propagation", "private",
                                 "sh", "-c", command},
        domain, dir + "/" + host + ".log");
  }

 private:
  /// Nothing of a run outlives its hosts (a launcher killed by the test
  /// leaves its nodes to stop by themselves: PR_SET_PDEATHSIG).
  std::string removal() const {
    std::string text;
    for (const auto& [name, a] : hosts_) text += "ip netns pids " + ns_of(name) + " 2>/dev/null | xargs -r kill -9; ";
    for (const auto& [name, a] : hosts_) text += "ip netns del " + ns_of(name) + " 2>/dev/null; ";
    return text + "ip netns del " + ns_of("switch") + " 2>/dev/null; true";
  }
  /// A shell in a session of its own (a kill of the test's process group
  /// misses it) that reads its pipe to the end, then removes the namespaces.
  /// The write end is close-on-exec: no process the test starts keeps it open.
  void start_guard() {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) return;
    const std::string script = "cat >/dev/null; " + removal();
    guard_ = fork();
    if (guard_ == 0) {
      setsid();
      dup2(fds[0], 0);  // the copy is not close-on-exec
      execl("/bin/sh", "sh", "-c", script.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    close(fds[0]);
    guard_pipe_ = fds[1];
  }

  std::string prefix_;
  Hosts hosts_;
  pid_t guard_ = -1;
  int guard_pipe_ = -1;
  bool ok_ = false;
};

/// A command run on a lab host: in its launcher's namespaces, with its
/// generated profiles.
inline std::string on_host(pid_t launcher, const std::string& dir, const std::string& host,
                           const std::string& command) {
  const std::string profiles = dir + "/" + host + ".xml";
  return "HX_DDS_PROFILES=" + profiles + " FASTRTPS_DEFAULT_PROFILES_FILE=" + profiles + " nsenter -t " +
         std::to_string(launcher) + " -n -m -u " + command;
}

/// `hx status --json` on a lab host, by component name; empty when it failed.
/// `fifo_priority` > 0: at that SCHED_FIFO priority (chrt).
inline std::map<std::string, YAML::Node> status_on(pid_t launcher, const std::string& dir, const std::string& host,
                                                   int domain, int fifo_priority = 0) {
  std::map<std::string, YAML::Node> out;
  int code = -1;
  const std::string chrt = fifo_priority > 0 ? "chrt -f " + std::to_string(fifo_priority) + " " : "";
  const std::string text = run_capture(
      on_host(launcher, dir, host,
              chrt + binary_dir() + "/hx status --json --timeout 3 --domain " + std::to_string(domain) +
                  " 2>/dev/null"),
      &code);
  if (code != 0) return out;
  try {
    const YAML::Node all = YAML::Load(text);
    for (std::size_t i = 0; i < all.size(); ++i) out[all[i]["component"].as<std::string>()] = all[i];
  } catch (const YAML::Exception&) {
  }
  return out;
}

}  // namespace hx::test
