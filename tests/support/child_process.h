// Real processes for integration tests: start an hx binary from build/bin,
// wait for it, signal it; killed (SIGKILL) on destruction if still running.
#pragma once

#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace hx::test {

inline std::string binary_dir() {
  const char* dir = std::getenv("HX_BINARY_DIR");
  return std::string(dir ? dir : ".") + "/bin";
}

/// A shell command running the hx CLI on `domain` (HX_DOMAIN).
inline std::string hx_command(int domain, const std::string& args) {
  return "HX_DOMAIN=" + std::to_string(domain) + " " + binary_dir() + "/hx " + args;
}

inline std::string source_dir() {
  const char* dir = std::getenv("HX_SOURCE_DIR");
  return dir ? dir : ".";
}

/// A fresh scratch directory for one test.
inline std::string scratch_dir(const std::string& name) {
  const std::string dir = std::string(std::getenv("HX_BINARY_DIR") ? std::getenv("HX_BINARY_DIR") : "/tmp") +
                          "/test-scratch/" + name;
  std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str());
  return dir;
}

class ChildProcess {
 public:
  /// Starts build/bin/<program> with `args`, stdout+stderr to `log_file`
  /// (or inherited when empty), with HX_DOMAIN=domain.
  ChildProcess(const std::string& program, const std::vector<std::string>& args, int domain,
               const std::string& log_file = "") {
    std::vector<std::string> text = {program.find('/') == std::string::npos ? binary_dir() + "/" + program : program};
    text.insert(text.end(), args.begin(), args.end());
    pid_ = fork();
    if (pid_ == 0) {
      setenv("HX_DOMAIN", std::to_string(domain).c_str(), 1);
      // A node's DDS Security identity is its own name (or its --identity),
      // never the one the test process uses for its participants.
      unsetenv("HX_SECURITY_IDENTITY");
      // Normal scheduling, whatever the test's own (a node sets its own).
      sched_param normal{};
      sched_setscheduler(0, SCHED_OTHER, &normal);
      if (!log_file.empty()) {
        FILE* f = std::fopen(log_file.c_str(), "w");
        if (f) {
          dup2(fileno(f), 1);
          dup2(fileno(f), 2);
        }
      }
      std::vector<char*> argv;
      for (std::string& a : text) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~ChildProcess() {
    if (running()) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running() {
    if (exited_) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      status_ = status;
      return false;
    }
    return true;
  }
  void signal(int sig) { kill(pid_, sig); }
  /// Waits up to `timeout`; returns the exit code, 128+signal, or -1 on timeout.
  int wait(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (running()) {
      if (std::chrono::steady_clock::now() > end) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_);
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
};

/// Polls `condition` every 10 ms for up to `seconds`; its last answer.
inline bool wait_until(const std::function<bool()>& condition, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return condition();
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs a command to completion, returning its stdout (stderr to the test log).
inline std::string run_capture(const std::string& command, int* exit_code = nullptr) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), pipe)) > 0) out.append(buf, n);
  const int status = pclose(pipe);
  if (exit_code) *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

}  // namespace hx::test
