// DDS Security (issue 13) with real processes on the loopback profile:
// `hx security init/add` makes a lab's CAs and identities; the cable gateway
// and the tension solver run secure; then
//  - an authenticated observer reads hx/cable/a/state (the loop runs: commands
//    accepted) and is refused hx/cable/a/command, for reading and for writing;
//  - a participant without security, or with a certificate of another CA,
//    reads nothing, and its commands never reach the gateway;
//  - an expired certificate or a missing identity stops the process at once
//    with a message naming the file;
//  - the recorder, with its grant, records the secure loop, and hx replay
//    into a secure lab needs the publishing grants of what it replays;
//  - the simulated lab (sim_lab.yaml) runs secure from a deployment file's
//    `security:` key: both loops answer their devices.
// DDS domains 140-147. Label `security`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

#include "hx/cablePubSubTypes.h"
#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "support/child_process.h"

namespace hx::test {
namespace {

std::string hx_command(const std::string& args) { return binary_dir() + "/hx " + args + " 2>&1"; }

/// The lab's security directories, made once: `lab` with the identities the
/// tests use, `other` a second lab (another CA) with an observer and a solver.
struct Labs {
  std::string root, lab, other;
};

const Labs& labs() {
  static const Labs l = [] {
    Labs x;
    x.root = scratch_dir("security");
    x.lab = x.root + "/lab";
    x.other = x.root + "/other";
    int code = -1;
    for (const std::string& args :
         {"security init " + x.lab, "security add " + x.lab + " cable_gateway --role cable_gateway",
          "security add " + x.lab + " tension_solver --role tension_solver",
          "security add " + x.lab + " observer --role observer",
          "security add " + x.lab + " recorder --role recorder", "security add " + x.lab + " replay --role replay",
          "security add " + x.lab + " scene_service --role scene_service",
          "security add " + x.lab + " lookup_service --role lookup_service",
          "security add " + x.lab + " frames --role frames",
          "security add " + x.lab + " dexmo_gateway --role dexmo_gateway",
          // The solver of platform a alone (issue 23: grants per instance).
          "security add " + x.lab + " tension_solver_a --role tension_solver --platform a", "security init " + x.other,
          "security add " + x.other + " observer --role observer",
          "security add " + x.other + " tension_solver --role tension_solver"}) {
      const std::string out = run_capture(hx_command(args), &code);
      EXPECT_EQ(code, 0) << "hx " << args << "\n" << out;
    }
    return x;
  }();
  return l;
}

/// commands_accepted of the newest of `samples` hx/cable/a/state samples read
/// with `security_args` ("" = no security); -1 when none was read.
long accepted_seen(int domain, const std::string& security_args, int samples = 3, double timeout_s = 8.0) {
  int code = -1;
  const std::string out = run_capture(hx_command("echo hx/cable/a/state -n " + std::to_string(samples) +
                                                 " --json --timeout " + std::to_string(timeout_s) + " --domain " +
                                                 std::to_string(domain) + " " + security_args),
                                      &code);
  const std::regex accepted("\"commands_accepted\":(\\d+)");
  long last = -1;
  for (auto it = std::sregex_iterator(out.begin(), out.end(), accepted); it != std::sregex_iterator(); ++it)
    last = std::stol((*it)[1].str());
  if (code != 0) return -1;
  return last;
}

/// The secure platform loop: the solver first, the gateway once it is up.
struct SecureLoop {
  SecureLoop(const std::string& lab, int domain, const std::string& dir)
      : solver("hx_tension_solver", {"--security", lab, "--log-level", "warn"}, domain, dir + "/solver.log") {
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    gateway = std::make_unique<ChildProcess>(
        "hx_cable_gateway",
        std::vector<std::string>{"--config", source_dir() + "/config/cable/gateway.yaml", "--security", lab,
                                 "--log-level", "warn"},
        domain, dir + "/gateway.log");
  }
  ChildProcess solver;
  std::unique_ptr<ChildProcess> gateway;
};

/// commands_accepted once the secure loop on `domain` runs: the first states
/// an observer reads may come before the gateway and the solver have
/// authenticated each other (0), so it reads again for up to 20 s.
long accepted_once_running(int domain, const std::string& dir) {
  long accepted = -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (accepted <= 0 && std::chrono::steady_clock::now() < deadline)
    accepted = accepted_seen(domain, "--security " + dir, 3, 15.0);
  return accepted;
}

/// A participant in this process with `identity` of `dir` (none: no security).
struct Env {
  Env(const std::string& dir, const std::string& identity) {
    if (dir.empty()) {
      unsetenv("HX_SECURITY_DIR");
    } else {
      setenv("HX_SECURITY_DIR", dir.c_str(), 1);
      setenv("HX_SECURITY_IDENTITY", identity.c_str(), 1);
    }
  }
  ~Env() {
    unsetenv("HX_SECURITY_DIR");
    unsetenv("HX_SECURITY_IDENTITY");
  }
};

/// Writes 500 ordinary-looking commands at ~1 kHz on `domain` (on `topic`);
/// false when the writer could not even be created (refused by the permissions).
bool flood_commands(int domain, const std::string& dir, const std::string& identity,
                    const std::string& topic = "hx/cable/a/command") {
  Env env(dir, identity);
  try {
    Participant p(ParticipantOptions{domain, "", "hx_loopback", "intruder"});
    Writer<hx::CableCommandPubSubType> w(p, topic, "control_fast", "intruder");
    hx::CableCommand c;
    for (int i = 0; i < 8; ++i) c.tension_n()[i] = 20.0;
    c.mode(hx::CABLE_HYBRID);
    for (int k = 0; k < 500; ++k) {
      w.write(c);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return true;
  } catch (const DdsError& e) {
    std::printf("[security] %s/%s: %s\n", dir.empty() ? "(no security)" : dir.c_str(), identity.c_str(), e.what());
    return false;
  }
}

TEST(Security, TheSecureLoopRunsAndOnlyGrantedParticipantsTakePart) {
  const Labs& l = labs();
  const int domain = 140;
  const std::string dir = scratch_dir("security_loop");
  SecureLoop loop(l.lab, domain, dir);
  ChildProcess& solver = loop.solver;
  ChildProcess& gateway = *loop.gateway;

  // The authenticated observer reads the state: the loop runs secure.
  const long first = accepted_once_running(domain, l.lab);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const long second = accepted_seen(domain, "--security " + l.lab);
  std::printf("[security] observer: commands_accepted %ld, 2 s later %ld\n", first, second);
  EXPECT_GT(first, 0) << "--- gateway\n" << read_file(dir + "/gateway.log") << "--- solver\n" << read_file(dir + "/solver.log");
  EXPECT_GT(second, first) << "the secure loop does not run";

  // It may not read the commands ...
  int code = -1;
  std::string out = run_capture(hx_command("echo hx/cable/a/command -n 1 --timeout 4 --domain " + std::to_string(domain) +
                                           " --security " + l.lab),
                                &code);
  EXPECT_NE(code, 0) << "the observer read hx/cable/a/command\n" << out;
  std::printf("[security] observer reading hx/cable/a/command: exit %d: %s", code, out.c_str());

  // ... nor write them: refused at creation, or never accepted.
  const bool created = flood_commands(domain, l.lab, "observer");
  std::printf("[security] observer's writer of hx/cable/a/command %s\n", created ? "created (samples must be dropped)"
                                                                               : "refused at creation");
  ASSERT_TRUE(gateway.running()) << read_file(dir + "/gateway.log");
  ASSERT_TRUE(solver.running()) << read_file(dir + "/solver.log");

  // The secure gateway still falls back to its safe state when its only
  // commander dies (its timing, 15 ms, is cable_scenario_test's).
  solver.signal(SIGKILL);
  EXPECT_EQ(solver.wait(std::chrono::seconds(2)), 128 + SIGKILL);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  out = run_capture(hx_command("echo hx/cable/a/state -n 1 --json --timeout 8 --domain " + std::to_string(domain) +
                               " --security " + l.lab),
                    &code);
  const std::size_t from = std::min(out.find("\"commanded_n\""), out.size());
  std::printf("[security] 1 s after kill -9 of the secure solver: %s", out.substr(from).c_str());
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("\"mode\":2,"), std::string::npos) << "not CABLE_SAFE: " << out;
  EXPECT_NE(out.find("\"commanded_n\":[1,1,1,1,1,1,1,1]"), std::string::npos) << "not at Tmin (1 N): " << out;
  EXPECT_TRUE(gateway.running()) << read_file(dir + "/gateway.log");
}

// Grants per instance: the identity of platform a's solver may write
// hx/cable/a/command and nothing of platform b (the permissions name a's
// topics, not hx/cable/*/...), and the solver run with it for platform b
// stops, naming the topic.
TEST(Security, OnePlatformsSolverMayCommandItsOwnPlatformAndNoOther) {
  const Labs& l = labs();
  const int domain = 143;
  const std::string permissions = read_file(l.lab + "/identities/tension_solver_a/permissions.xml");
  EXPECT_NE(permissions.find("<topic>hx/cable/a/command</topic>"), std::string::npos) << permissions;
  EXPECT_EQ(permissions.find("hx/cable/*/"), std::string::npos) << permissions;
  EXPECT_TRUE(flood_commands(domain, l.lab, "tension_solver_a", "hx/cable/a/command"));
  EXPECT_FALSE(flood_commands(domain, l.lab, "tension_solver_a", "hx/cable/b/command"));
  int code = 0;
  const std::string out = run_capture("HX_DOMAIN=" + std::to_string(domain) + " HX_SECURITY_DIR=" + l.lab +
                                          " HX_SECURITY_IDENTITY=tension_solver_a " + binary_dir() +
                                          "/hx_tension_solver --platform b --duration 5 2>&1",
                                      &code);
  EXPECT_NE(code, 0) << out;
  EXPECT_NE(out.find("hx/cable/b/"), std::string::npos) << out;
}

TEST(Security, WithoutSecurityOrWithAnotherCaNothingIsReadAndNoCommandArrives) {
  const Labs& l = labs();
  const int domain = 141;
  const std::string dir = scratch_dir("security_outsiders");
  // The gateway alone: every command it accepts would be an outsider's.
  ChildProcess gateway("hx_cable_gateway",
                       {"--config", source_dir() + "/config/cable/gateway.yaml", "--security", l.lab, "--log-level",
                        "warn"},
                       domain, dir + "/gateway.log");
  EXPECT_EQ(accepted_seen(domain, "--security " + l.lab, 1, 15.0), 0) << read_file(dir + "/gateway.log");

  // It discovers nothing: no topic at all, where an observer of the lab sees the gateway's.
  int code = -1;
  const std::string outsider = run_capture(
      binary_dir() + "/hx topics --json --duration 4 --domain " + std::to_string(domain) + " 2>/dev/null", &code);
  const std::string insider = run_capture(binary_dir() + "/hx topics --json --duration 6 --domain " +
                                              std::to_string(domain) + " --security " + l.lab + " 2>/dev/null",
                                          &code);
  std::printf("[security] hx topics without security: %s[security] hx topics as the lab's observer: %.300s\n",
              outsider.c_str(), insider.c_str());
  EXPECT_EQ(outsider.find("hx/"), std::string::npos) << "a participant without security discovered: " << outsider;
  EXPECT_NE(insider.find("hx/cable/a/state"), std::string::npos) << insider;
  EXPECT_EQ(accepted_seen(domain, "", 1, 4.0), -1) << "a participant without security read hx/cable/a/state";
  EXPECT_EQ(accepted_seen(domain, "--security " + l.other, 1, 4.0), -1)
      << "a participant with another CA's certificate read hx/cable/a/state";

  EXPECT_TRUE(flood_commands(domain, "", ""));  // nothing refuses it locally: the gateway does
  // Another lab's solver: granted hx/cable/a/command by its own CA, so its
  // writer exists; it never authenticates with this lab.
  EXPECT_TRUE(flood_commands(domain, l.other, "tension_solver"));
  flood_commands(domain, l.lab, "observer");
  const long accepted = accepted_seen(domain, "--security " + l.lab);
  std::printf("[security] after 500 commands each from no security, another lab's solver and this lab's observer: commands_accepted %ld\n",
              accepted);
  EXPECT_EQ(accepted, 0);
  ASSERT_TRUE(gateway.running()) << read_file(dir + "/gateway.log");
}

TEST(Security, AnExpiredCertificateOrAMissingIdentityStopsTheProcessNamingTheFile) {
  const Labs& l = labs();
  // An identity whose certificate, from the lab's own CA, expired in 2020.
  const std::string expired = l.lab + "/identities/expired";
  std::filesystem::create_directories(expired);
  const std::string ca = l.root + "/expired_ca";
  std::filesystem::create_directories(ca);
  std::ofstream(ca + "/index.txt").close();
  std::ofstream(ca + "/serial") << "1000\n";
  std::ofstream(ca + "/ca.cnf") << "[ca]\ndefault_ca = d\n[d]\ndatabase = " << ca << "/index.txt\nnew_certs_dir = " << ca
                                << "\nserial = " << ca << "/serial\ndefault_md = sha256\npolicy = p\n[p]\n"
                                << "organizationName = supplied\ncommonName = supplied\n";
  int code = -1;
  std::string out = run_capture("openssl req -new -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -keyout " +
                                    expired + "/key.pem -out " + ca + "/req.csr -subj '/O=hx lab/CN=expired' 2>&1 && " +
                                    "openssl ca -batch -config " + ca + "/ca.cnf -cert " + l.lab + "/identity_ca.pem" +
                                    " -keyfile " + l.lab + "/identity_ca.key -in " + ca + "/req.csr -out " + expired +
                                    "/cert.pem -startdate 20200101000000Z -enddate 20200201000000Z -notext 2>&1",
                                &code);
  ASSERT_EQ(code, 0) << out;
  std::filesystem::copy_file(l.lab + "/identities/observer/permissions.p7s", expired + "/permissions.p7s",
                             std::filesystem::copy_options::overwrite_existing);

  out = run_capture(hx_command("echo hx/cable/a/state -n 1 --timeout 2 --domain 142 --security " + l.lab +
                               " --identity expired"),
                    &code);
  std::printf("[security] expired certificate: exit %d: %s", code, out.c_str());
  EXPECT_NE(code, 0);
  EXPECT_NE(out.find(expired + "/cert.pem"), std::string::npos) << out;
  EXPECT_NE(out.find("expired on"), std::string::npos) << out;

  // A node without its identity does not start (and never runs unsecured).
  const std::string dir = scratch_dir("security_missing");
  ChildProcess gateway("hx_cable_gateway",
                       {"--config", source_dir() + "/config/cable/gateway.yaml", "--security", l.lab, "--identity",
                        "nobody", "--log-level", "warn"},
                       143, dir + "/gateway.log");
  EXPECT_NE(gateway.wait(std::chrono::seconds(10)), 0);
  const std::string log = read_file(dir + "/gateway.log");
  std::printf("[security] missing identity: %s", log.c_str());
  EXPECT_NE(log.find(l.lab + "/identities/nobody/cert.pem"), std::string::npos) << log;
  EXPECT_NE(log.find("hx security add"), std::string::npos) << log;
}

/// The topics of `hx info --json FILE` with their message counts.
std::map<std::string, long> messages_per_topic(const std::string& file, std::string* out_text = nullptr) {
  int code = -1;
  const std::string out = run_capture(binary_dir() + "/hx info --json " + file + " 2>/dev/null", &code);
  if (out_text) *out_text = out;
  std::map<std::string, long> counts;
  if (code != 0) return counts;
  const YAML::Node info = YAML::Load(out);
  for (std::size_t i = 0; i < info["topics"].size(); ++i)
    counts[info["topics"][i]["topic"].as<std::string>()] = info["topics"][i]["messages"].as<long>();
  return counts;
}

TEST(Security, TheRecorderRecordsTheSecureLoopAndReplayNeedsThePublishingGrants) {
  const Labs& l = labs();
  const int domain = 144;
  const std::string dir = scratch_dir("security_record");
  const std::string file = dir + "/secure.mcap";
  {
    ChildProcess recorder("hx_recorder", {"-o", file, "--security", l.lab, "--log-level", "warn"}, domain,
                          dir + "/recorder.log");
    SecureLoop loop(l.lab, domain, dir);
    // Until the observer sees the loop run, then 3 s more of it.
    EXPECT_GT(accepted_once_running(domain, l.lab), 0) << read_file(dir + "/gateway.log");
    std::this_thread::sleep_for(std::chrono::seconds(3));
    recorder.signal(SIGINT);
    EXPECT_EQ(recorder.wait(std::chrono::seconds(10)), 0) << read_file(dir + "/recorder.log");
  }
  std::string info;
  std::map<std::string, long> counts = messages_per_topic(file, &info);
  std::printf("[security] the recorder's file: hx/cable/a/state %ld, hx/cable/a/command %ld, hx/cable/a/effector %ld, "
              "hx/diagnostics/status %ld messages\n",
              counts["hx/cable/a/state"], counts["hx/cable/a/command"], counts["hx/cable/a/effector"],
              counts["hx/diagnostics/status"]);
  // Every topic of the loop, the commands included (its grant reads them all).
  EXPECT_GT(counts["hx/cable/a/state"], 1000) << info << read_file(dir + "/recorder.log");
  EXPECT_GT(counts["hx/cable/a/command"], 500) << info;
  EXPECT_GT(counts["hx/cable/a/effector"], 500) << info;
  EXPECT_GT(counts["hx/diagnostics/status"], 2) << info;
  EXPECT_EQ(read_file(dir + "/recorder.log").find("cannot record"), std::string::npos) << read_file(dir + "/recorder.log");

  // Replay as the observer: no grant to publish, said before anything is sent.
  int code = -1;
  const std::string replay = "replay " + file + " --wait-readers 0 --domain 145 --security " + l.lab;
  std::string out = run_capture(hx_command(replay + " --topics hx/cable/a/state"), &code);
  std::printf("[security] replay as the observer: exit %d: %s", code, out.c_str());
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("identity 'observer' in " + l.lab + " (role observer) may not publish hx/cable/a/state"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("--identity replay"), std::string::npos) << out;
  // The replay role: every topic but the devices' commands.
  out = run_capture(hx_command(replay + " --identity replay"), &code);
  std::printf("[security] replay of everything as 'replay': exit %d: %s", code, out.c_str());
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("may not publish hx/cable/a/command"), std::string::npos) << out;
  EXPECT_EQ(out.find("hx/cable/a/state"), std::string::npos) << out;

  // With the grant, the replayed states reach an authenticated observer.
  ChildProcess echo("hx", {"echo", "hx/cable/a/state", "-n", "20", "--timeout", "30", "--security", l.lab}, 145,
                    dir + "/echo.log");
  out = run_capture(hx_command("replay " + file + " --topics hx/cable/a/state --identity replay --wait-readers 1 "
                               "--wait-timeout 20 --quiet --domain 145 --security " + l.lab),
                    &code);
  EXPECT_EQ(code, 0) << out;
  EXPECT_EQ(echo.wait(std::chrono::seconds(30)), 0) << read_file(dir + "/echo.log");
  const std::string echoed = read_file(dir + "/echo.log");
  EXPECT_NE(echoed.find("commands_accepted"), std::string::npos) << echoed;
}

/// `field` of `component` in `hx status --json`, NaN when absent.
double status_value(const YAML::Node& status, const std::string& component, const std::string& field) {
  for (std::size_t i = 0; i < status.size(); ++i) {
    if (status[i]["component"].as<std::string>() != component) continue;
    const YAML::Node v = status[i][field] ? status[i][field] : status[i]["values"][field];
    try {
      return v ? v.as<double>() : std::nan("");
    } catch (const YAML::Exception&) {
      return std::nan("");
    }
  }
  return std::nan("");
}

TEST(Security, TheSimulatedLabRunsSecureFromItsDeploymentFile) {
  const Labs& l = labs();
  const int domain = 146;
  const std::string dir = scratch_dir("security_lab");
  // sim_lab.yaml with the deployment file's security key.
  YAML::Node lab = YAML::LoadFile(source_dir() + "/config/deploy/sim_lab.yaml");
  lab["working_directory"] = source_dir();
  YAML::Node security;
  security["directory"] = l.lab;
  lab["security"] = security;
  YAML::Emitter emitter;
  emitter << lab;
  const std::string file = dir + "/secure_lab.yaml";
  std::ofstream(file) << emitter.c_str() << "\n";

  ChildProcess launch("hx", {"launch", file, "--duration", "40"}, domain, dir + "/launch.log");
  auto status = [&] {
    int code = -1;
    const std::string out = run_capture(binary_dir() + "/hx status --json --timeout 6 --domain " +
                                            std::to_string(domain) + " --security " + l.lab + " 2>/dev/null",
                                        &code);
    return out.empty() || out[0] != '[' ? YAML::Node() : YAML::Load(out);
  };
  // Until both gateways take commands (the scene loads ~2 s, the glove starts 3 s after it).
  YAML::Node first;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(25);
  while (std::chrono::steady_clock::now() < deadline) {
    first = status();
    if (status_value(first, "dexmo_gateway", "commands_accepted") > 30 &&
        status_value(first, "cable_gateway", "commands_accepted") > 1000)
      break;
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(6));
  const YAML::Node second = status();
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(second.IsSequence()) << read_file(dir + "/launch.log");
  const double cable_rate = status_value(second, "cable_gateway", "rate_hz");
  const double cable_answers =
      (status_value(second, "cable_gateway", "commands_accepted") - status_value(first, "cable_gateway", "commands_accepted")) / dt;
  const double glove_answers =
      (status_value(second, "dexmo_gateway", "commands_accepted") - status_value(first, "dexmo_gateway", "commands_accepted")) / dt;
  std::printf("[security] secure simulated lab: %zu components; cable gateway loop %.0f Hz, %.0f commands/s accepted, "
              "answer latency p50 %.0f us p99 %.0f us, stale %.0f permille; glove %.1f commands/s accepted, answer "
              "latency p50 %.0f us\n",
              second.size(), cable_rate, cable_answers, status_value(second, "cable_gateway", "answer_latency_p50_us"),
              status_value(second, "cable_gateway", "answer_latency_p99_us"),
              status_value(second, "cable_gateway", "stale_permille"), glove_answers,
              status_value(second, "dexmo_gateway", "answer_latency_p50_us"));
  // Every component is there and both loops answer their devices, judged
  // against each gateway's own loop rate so that a slow host slows both
  // sides alike. (How fast they answer is bench/security_cost.sh's.)
  // Every component is there: frames, scene, solver, two gateways, lookup.
  // One hx status may miss one (its participant authenticates with each
  // node in turn, six of them on two loaded cores): the union of this one and
  // up to three more.
  std::set<std::string> seen;
  auto add_seen = [&seen](const YAML::Node& s) {
    if (!s.IsSequence()) return;
    for (std::size_t i = 0; i < s.size(); ++i) seen.insert(s[i]["component"].as<std::string>());
  };
  add_seen(second);
  for (int i = 0; i < 3 && seen.size() < 6; ++i) add_seen(status());
  EXPECT_EQ(seen.size(), 6u) << read_file(dir + "/launch.log");
  // Both loops close through the secure links: the gateways keep taking the
  // solver's and the lookup's commands. How many of the cycles get one is
  // the host's: the secure lab alone holds this 2-core machine at 100 % CPU
  // (solver 61 %, gateway 48 %, scene 44 %, lookup 26 %), and the share of
  // answered cycles went from 0.8 to 0.34 between two runs of one build
  // (CI saw 0.45), so it is bench/security_cost.sh's figure, not an
  // assertion. A link that security refuses answers none.
  EXPECT_GT(cable_answers, 0.1 * cable_rate) << read_file(dir + "/launch.log");
  // Commands come one per glove state (30 Hz before issue 24): at least half
  // of the old 30 % share, the bound this loaded secure lab was held to.
  const double glove_rate = status_value(second, "dexmo_gateway", "rate_hz");
  EXPECT_GT(glove_answers, 0.5 * 0.3 * glove_rate) << read_file(dir + "/launch.log");
  launch.signal(SIGINT);
  EXPECT_EQ(launch.wait(std::chrono::seconds(20)), 0) << read_file(dir + "/launch.log");
  const std::string log = read_file(dir + "/launch.log");
  EXPECT_NE(log.find("DDS Security on (" + l.lab + "): 6 identities checked"), std::string::npos) << log;
}

TEST(Security, ALabFileRefusesSecurityWithDiscoveryServersAndAMissingIdentityBeforeAnyNodeStarts) {
  const Labs& l = labs();
  const std::string dir = scratch_dir("security_refused");
  int code = -1;
  // A node whose identity was never issued: nothing starts.
  std::ofstream(dir + "/missing.yaml") << "name: missing\nworking_directory: " << source_dir()
                                       << "\nsecurity: {directory: " << l.lab
                                       << "}\nnodes:\n  - {name: tension_solver, command: hx_tension_solver}\n"
                                          "  - {name: stranger, command: hx_tension_solver, args: [--name, stranger]}\n";
  std::string out = run_capture(hx_command("launch " + dir + "/missing.yaml --duration 5 --domain 147"), &code);
  std::printf("[security] a node without an identity: exit %d: %s", code, out.c_str());
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find(l.lab + "/identities/stranger/cert.pem: missing"), std::string::npos) << out;
  EXPECT_EQ(out.find("started tension_solver"), std::string::npos) << out;
  // --security beside a file that names another directory.
  out = run_capture(hx_command("launch " + dir + "/missing.yaml --duration 5 --domain 147 --security " + l.other), &code);
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("give one of them"), std::string::npos) << out;
  // $HX_SECURITY_DIR with discovery servers (the file's own key is refused by its loader: lab_test).
  std::ofstream(dir + "/server.yaml") << "name: server\nworking_directory: " << source_dir()
                                      << "\nhosts:\n  - {name: a, address: 10.88.7.1}\n"
                                         "discovery: {mode: server, servers: [a]}\n"
                                         "nodes:\n  - {name: tension_solver, command: hx_tension_solver, host: a}\n";
  out = run_capture(hx_command("launch " + dir + "/server.yaml --host a --duration 5 --domain 147 --security " + l.lab),
                    &code);
  std::printf("[security] security with discovery servers: exit %d: %s", code, out.c_str());
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("aborts inside Fast DDS 2.9"), std::string::npos) << out;
}

}  // namespace
}  // namespace hx::test
