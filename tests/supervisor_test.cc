// hx launch's supervisor against real processes (domains 110-114):
// - kill -9 of the scene service in the simulated lab: it is restarted, the
//   device gateways keep running (the same processes), hx status shows the
//   restart, and both loops through the scene resume by themselves;
// - a node that keeps failing is given up after max_restarts while the rest
//   goes on, and hx launch then exits non-zero naming it;
// - a stop_on_exit node stops the deployment; a configuration error (exit
//   status 2) is not restarted;
// - a supervisor killed with -9 leaves no node running.
// Times (kill to restart) are printed, not asserted: docs/reliability.md.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <map>
#include <regex>

#include "support/child_process.h"
#include "support/status.h"

namespace hx::test {
namespace {

TEST(Supervisor, KilledSceneServiceIsRestartedWhileTheGatewaysGoOnAndTheLoopsResume) {
  constexpr int kDomain = 110;
  const std::string dir = scratch_dir("supervisor_lab");
  ChildProcess lab("hx", {"launch", source_dir() + "/config/deploy/sim_lab.yaml", "--duration", "40"}, kDomain,
                   dir + "/launch.log");
  std::map<std::string, YAML::Node> before;
  ASSERT_TRUE(wait_until(
      [&] {
        before = status_by_name(kDomain);
        return before.count("scene_service") && before.count("cable_gateway") && before.count("dexmo_gateway") &&
               before.count("lookup_service") && before.count("tension_solver") &&
               value_of(before["dexmo_gateway"], "commands_accepted") > 30;
      },
      25.0))
      << read_file(dir + "/launch.log");
  const auto scene_pid = before["scene_service"]["pid"].as<pid_t>();
  const auto cable_pid = before["cable_gateway"]["pid"].as<pid_t>();
  const auto dexmo_pid = before["dexmo_gateway"]["pid"].as<pid_t>();
  ASSERT_EQ(kill(scene_pid, SIGKILL), 0);
  const auto killed = std::chrono::steady_clock::now();

  // Restarted (a new process, counted), the gateways untouched.
  std::map<std::string, YAML::Node> after;
  ASSERT_TRUE(wait_until(
      [&] {
        after = status_by_name(kDomain);
        return after.count("scene_service") && after["scene_service"]["pid"].as<pid_t>() != scene_pid &&
               after["scene_service"]["state"].as<std::string>() == "running";
      },
      20.0))
      << read_file(dir + "/launch.log");
  const double to_running_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  EXPECT_EQ(value_of(after["scene_service"], "restarts"), 1.0);
  EXPECT_EQ(after["cable_gateway"]["pid"].as<pid_t>(), cable_pid);
  EXPECT_EQ(after["dexmo_gateway"]["pid"].as<pid_t>(), dexmo_pid);
  EXPECT_TRUE(lab.running());
  const std::string log = read_file(dir + "/launch.log");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(restarted scene_service \(pid \d+, restart 1, (\d+) ms after it ended\))")))
      << log;
  EXPECT_NE(log.find("scene_service ended (killed by signal 9 (Killed)); restarting it in 100 ms"), std::string::npos) << log;
  std::printf("[supervisor] scene_service killed: started again %s ms after it ended; running (status) %.2f s after the kill\n",
              m[1].str().c_str(), to_running_s);

  // Both loops through the scene go on by themselves: the glove's commands
  // (curve hits from the new scene service) and the platform's contact.
  const double accepted = value_of(after["dexmo_gateway"], "commands_accepted");
  std::map<std::string, YAML::Node> later;
  EXPECT_TRUE(wait_until(
      [&] {
        later = status_by_name(kDomain);
        return later.count("dexmo_gateway") && value_of(later["dexmo_gateway"], "commands_accepted") > accepted + 30;
      },
      15.0))
      << "the glove loop did not resume";
  int code = -1;
  const std::string hits = run_capture(hx_command(kDomain, "echo hx/scene/right/curve_hits -n 3 --json 2>&1"), &code);
  EXPECT_EQ(code, 0) << hits;
  const std::string contact = run_capture(hx_command(kDomain, "echo hx/scene/a/effector_contact -n 3 --json 2>&1"), &code);
  EXPECT_EQ(code, 0) << contact;
  EXPECT_NE(contact.find("\"source\":\"scene_service\""), std::string::npos) << contact;

  lab.signal(SIGINT);
  EXPECT_EQ(lab.wait(std::chrono::seconds(15)), 0) << read_file(dir + "/launch.log");
}

std::string write_deployment(const std::string& dir, const std::string& body) {
  const std::string file = dir + "/deployment.yaml";
  std::ofstream(file) << "name: test\nworking_directory: .\nnodes:\n" << body;
  return file;
}

TEST(Supervisor, ANodeThatKeepsFailingIsGivenUpWhileTheOthersGoOn) {
  const std::string dir = scratch_dir("supervisor_give_up");
  const std::string file = write_deployment(dir,
                                            "  - name: sleeper\n    command: sleep\n    args: ['30']\n"
                                            "  - name: crasher\n    command: sh\n    args: [-c, 'exit 3']\n"
                                            "    max_restarts: 3\n    restart_window_s: 60\n");
  int code = -1;
  const auto start = std::chrono::steady_clock::now();
  const std::string out = run_capture(hx_command(111, "launch " + file + " --duration 5 2>&1"), &code);
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("restarted crasher (pid"), std::string::npos) << out;
  EXPECT_NE(out.find("restart 3,"), std::string::npos) << out;
  EXPECT_EQ(out.find("restart 4,"), std::string::npos) << out;
  EXPECT_NE(out.find("crasher ended (exit status 3), not restarted: restarted 3 times within 60 s (max_restarts 3): giving up"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("given up after too many restarts: crasher"), std::string::npos) << out;
  EXPECT_GE(elapsed_s, 4.5) << "the deployment went on until --duration";
}

TEST(Supervisor, NodesDoNotOutliveAKilledSupervisor) {
  const std::string dir = scratch_dir("supervisor_killed");
  const std::string file = write_deployment(dir,
                                            "  - name: a\n    command: sleep\n    args: ['60']\n"
                                            "  - name: b\n    command: sleep\n    args: ['60']\n");
  ChildProcess lab("hx", {"launch", file}, 114, dir + "/launch.log");
  std::vector<pid_t> nodes;
  ASSERT_TRUE(wait_until(
      [&] {
        nodes.clear();
        const std::string log = read_file(dir + "/launch.log");
        static const std::regex started(R"(started [ab] \(pid (\d+)\))");
        for (std::sregex_iterator it(log.begin(), log.end(), started), end; it != end; ++it)
          nodes.push_back(std::stoi((*it)[1].str()));
        return nodes.size() == 2;
      },
      10.0))
      << read_file(dir + "/launch.log");
  lab.signal(SIGKILL);
  EXPECT_EQ(lab.wait(std::chrono::seconds(5)), 128 + SIGKILL);
  // Gone (reaped by init once they die): a supervisor restarted by systemd
  // would otherwise start a second copy of each.
  auto alive = [](pid_t pid) {  // a zombie (dead, not yet reaped) is not alive
    const std::string stat = read_file("/proc/" + std::to_string(pid) + "/stat");
    const std::size_t paren = stat.rfind(')');
    return paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] != 'Z';
  };
  for (pid_t pid : nodes)
    EXPECT_TRUE(wait_until([&] { return !alive(pid); }, 5.0)) << "node pid " << pid << " outlived hx launch";
}

TEST(Supervisor, AStopOnExitNodeStopsTheDeploymentAndAConfigErrorIsNotRestarted) {
  {
    const std::string dir = scratch_dir("supervisor_stop_on_exit");
    const std::string file = write_deployment(dir,
                                              "  - name: sleeper\n    command: sleep\n    args: ['30']\n"
                                              "  - name: last\n    command: sh\n    args: [-c, 'sleep 0.5; exit 4']\n"
                                              "    restart: never\n    stop_on_exit: true\n");
    int code = -1;
    const std::string out = run_capture(hx_command(112, "launch " + file + " --duration 20 2>&1"), &code);
    EXPECT_EQ(code, 4) << out;
    EXPECT_NE(out.find("last ended (exit status 4), not restarted: restart: never; it is marked stop_on_exit"),
              std::string::npos)
        << out;
  }
  {
    const std::string dir = scratch_dir("supervisor_config_error");
    const std::string file = write_deployment(dir,
                                              "  - name: sleeper\n    command: sleep\n    args: ['30']\n"
                                              "  - name: misconfigured\n    command: sh\n    args: [-c, 'exit 2']\n"
                                              "    restart: always\n");
    int code = -1;
    const std::string out = run_capture(hx_command(113, "launch " + file + " --duration 2 2>&1"), &code);
    EXPECT_EQ(code, 0) << out;  // not given up: never restarted, and the rest went on
    EXPECT_NE(out.find("misconfigured ended (exit status 2), not restarted: a configuration error"), std::string::npos)
        << out;
    EXPECT_EQ(out.find("restarted misconfigured"), std::string::npos) << out;
  }
  // A bad restart mode names the file, the line and the value.
  const std::string dir = scratch_dir("supervisor_bad_policy");
  const std::string file = write_deployment(dir, "  - name: a\n    command: sleep\n    restart: sometimes\n");
  int code = -1;
  const std::string out = run_capture(hx_command(113, "launch " + file + " 2>&1"), &code);
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("deployment.yaml:6: nodes[0].restart: expected never, on-failure or always, not 'sometimes'"),
            std::string::npos)
      << out;
}

}  // namespace
}  // namespace hx::test
