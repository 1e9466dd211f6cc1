// The lab across three hosts (ctest -L multihost): network namespaces made
// and removed by the test (support/netns_lab.h), one per host (devices,
// compute, workstation) on a bridge of their own, each with its own /dev/shm
// and host name, as three machines would be. Nothing touches a real
// interface: the addresses (10.88.0.11-13, from config/deploy/three_hosts.yaml)
// exist only inside the namespaces. Needs root (ip netns).
//
// Simple discovery (the lab file as shipped), domain 130:
//   - the loops run across hosts; their latencies, by the gateways' seq
//     echoes on the device host's clock, are printed;
//   - hx topics / hx echo on the workstation see every topic, and a Fast DDS
//     client that knows only the host addresses subscribes;
//   - kill -9 of the recorder: restarted, a new file, the old one kept;
//   - the link between devices and compute is cut for 5 s: the gateways go
//     safe, the loops resume after it heals without a restart;
//   - kill -9 of each compute component in turn: restarted within 1 s, the
//     gateways stay safe meanwhile, the loops resume;
//   - the workstation's recording of all that: for every device state, a
//     gateway without a command for longer than its timeout + 10 ms (cable:
//     5 + 10 ms, every string at Tmin) or 100 ms + one period (glove:
//     stiffness 0) is safe; hx info reports the partition as silences.
// Discovery-server mode (two servers, on compute and workstation), domain
// 131: the tools and the third-party client see the lab; a server killed
// with -9 is restarted and the loops never stop.
// Times are printed (docs/performance.md, docs/reliability.md); the bounds
// asserted are those of the issue, in the gateways' own stamps.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "hx/cablePubSubTypes.h"
#include "hx/glovePubSubTypes.h"
#include "hx/recorder/mcap_reader.h"
#include "support/child_process.h"
#include "support/netns_lab.h"
#include "support/recorded_messages.h"

namespace hx::test {
namespace {

const NetLab::Hosts kHosts = {{"devices", "10.88.0.11"}, {"compute", "10.88.0.12"}, {"workstation", "10.88.0.13"}};

int64_t realtime_ns() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

/// The lab file as shipped, with this checkout as working directory and the
/// recordings in `dir`; `discovery` replaces its discovery section.
std::string write_lab(const std::string& dir, const std::string& discovery) {
  std::string text = read_file(source_dir() + "/config/deploy/three_hosts.yaml");
  text = std::regex_replace(text, std::regex("working_directory: \\.\\./\\.\\."), "working_directory: " + source_dir());
  text = std::regex_replace(text, std::regex("--output-dir, recordings"), "--output-dir, " + dir + "/recordings");
  text = std::regex_replace(text, std::regex("\ndiscovery:\n  mode: simple\n"), "\ndiscovery:\n" + discovery);
  const std::string file = dir + "/lab.yaml";
  std::ofstream(file) << text;
  return file;
}

/// A value of a component's status; 0 when absent, NaN when not a number
/// (hx status --json writes a non-finite value as "nan" / "inf").
double value_of(const YAML::Node& component, const std::string& name) {
  const YAML::Node v = component["values"][name];
  if (!v) return 0.0;
  double d = NAN;
  return YAML::convert<double>::decode(v, d) ? d : NAN;
}

/// The commands a gateway has taken, from its newest state sample
/// (hx echo on `host`); -1 when none came.
double accepted_on(pid_t launcher, const std::string& dir, const std::string& host, int domain, const char* topic) {
  const std::string out = run_capture(on_host(launcher, dir, host,
                                              binary_dir() + "/hx echo " + topic + " -n 1 --json --timeout 3 --domain " +
                                                  std::to_string(domain) + " 2>/dev/null"));
  std::smatch m;
  return std::regex_search(out, m, std::regex("\"commands_accepted\":(\\d+)")) ? std::stod(m[1].str()) : -1.0;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// ----------------------------------------------------------- the recording

struct DeviceState {
  int64_t stamp_ns = 0;
  uint64_t seq = 0;
  uint64_t accepted = 0;
  uint64_t timeouts = 0;
  bool safe = false;  // cable: every string at Tmin; glove: safe_state (stiffness 0)
};

struct Recording {
  std::vector<DeviceState> cable, glove;  // in stamp order
};

Recording read_recording(const std::string& file, double tmin_n) {
  Recording r;
  recorder::McapReader reader = recorder::McapReader::openFile(file);
  CableState cable;
  GloveState glove;
  reader.readMessages(recorder::ReadOrder::kLogTime, [&](const recorder::MessageView& m) {
    if (m.channel->topic == "hx/cable/a/state" && decode<CableStatePubSubType>(m, cable)) {
      bool at_min = true;
      for (double t : cable.commanded_n()) at_min = at_min && t <= tmin_n + 1e-9;
      r.cable.push_back({cable.header().stamp_ns(), cable.header().seq(), cable.commands_accepted(),
                         cable.command_timeouts(), at_min});
    } else if (m.channel->topic == "hx/glove/right/state" && decode<GloveStatePubSubType>(m, glove)) {
      r.glove.push_back({glove.header().stamp_ns(), glove.header().seq(), glove.commands_accepted(),
                         glove.command_timeouts(), glove.safe_state()});
    }
    return true;
  });
  for (auto* v : {&r.cable, &r.glove})
    std::sort(v->begin(), v->end(), [](const DeviceState& a, const DeviceState& b) { return a.seq < b.seq; });
  return r;
}

/// A device's states against its safety bound: a state taken longer than
/// `bound_ns` after the first state that showed the last accepted command
/// must be safe. (When the recorder missed that first state, the one it has
/// is later, so the check only gets milder, never wrong.) Returns how many
/// states were that far from their last command.
struct SafetyCheck {
  uint64_t beyond_bound = 0;  // states that had to be safe
  uint64_t unsafe = 0;        // ... and were not
  std::string first_unsafe;
};

SafetyCheck check_safety(const std::vector<DeviceState>& states, int64_t bound_ns) {
  SafetyCheck c;
  int64_t command_ns = 0;
  uint64_t accepted = 0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const DeviceState& s = states[i];
    if (i == 0 || s.accepted != accepted) {
      accepted = s.accepted;
      command_ns = s.stamp_ns;
      continue;
    }
    if (accepted == 0 || s.stamp_ns - command_ns <= bound_ns) continue;
    ++c.beyond_bound;
    if (!s.safe && c.unsafe++ == 0)
      c.first_unsafe = "seq " + std::to_string(s.seq) + ", " + std::to_string((s.stamp_ns - command_ns) / 1000) +
                       " us after its last command";
  }
  return c;
}

/// What a device did around an outage that began at `from_ns`: its first
/// command timeout after it (the safe-state entry, counted by the gateway),
/// the last command before that, when it was safe (cable: every string at
/// Tmin; glove: stiffness 0), when commands came again.
struct Outage {
  double last_command_ms = NAN;  // from from_ns (negative: before it)
  double safe_after_command_ms = NAN;
  double resumed_ms = NAN;       // first accepted command after the timeout, from from_ns
  bool went_safe = false;
};

Outage outage(const std::vector<DeviceState>& states, int64_t from_ns, int64_t until_ns) {
  Outage o;
  std::size_t timeout = states.size();
  for (std::size_t i = 1; i < states.size(); ++i)
    if (states[i].stamp_ns > from_ns && states[i].stamp_ns < until_ns && states[i].timeouts > states[i - 1].timeouts) {
      timeout = i;
      break;
    }
  if (timeout == states.size()) return o;
  std::size_t command = timeout;
  while (command > 0 && states[command - 1].accepted == states[timeout].accepted) --command;
  o.last_command_ms = 1e-6 * static_cast<double>(states[command].stamp_ns - from_ns);
  for (std::size_t i = timeout; i < states.size() && states[i].accepted == states[timeout].accepted; ++i)
    if (states[i].safe) {
      o.went_safe = true;
      o.safe_after_command_ms = 1e-6 * static_cast<double>(states[i].stamp_ns - states[command].stamp_ns);
      break;
    }
  for (std::size_t i = timeout + 1; i < states.size(); ++i)
    if (states[i].accepted > states[timeout].accepted) {
      o.resumed_ms = 1e-6 * static_cast<double>(states[i].stamp_ns - from_ns);
      break;
    }
  return o;
}

// ------------------------------------------------------------------ tests

const std::vector<std::string> kLabTopics = {
    "hx/cable/a/command",  "hx/cable/a/effector", "hx/cable/a/sim_truth", "hx/cable/a/state",         "hx/cable/a/wrench_request",
    "hx/diagnostics/status", "hx/glove/right/command", "hx/glove/right/state", "hx/frames/static",     "hx/lookup/right/frames",
    "hx/lookup/right/tables",  "hx/scene/right/curve_hits", "hx/scene/a/effector_contact", "hx/scene/info"};
const std::vector<std::string> kComponents = {"frames",        "scene_service", "tension_solver", "lookup_service",
                                              "cable_gateway", "dexmo_gateway", "recorder"};

bool all_running(const std::map<std::string, YAML::Node>& s) {
  for (const std::string& c : kComponents)
    if (!s.count(c) || s.at(c)["state"].as<std::string>() != "running") return false;
  return value_of(s.at("dexmo_gateway"), "commands_accepted") > 30 &&
         value_of(s.at("cable_gateway"), "answer_latency_p50_us") > 0;
}

struct Crash {
  std::string component;
  int64_t killed_ns;
  std::string restarted_ms;
};

class MultiHost : public ::testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0) GTEST_FAIL() << "the multihost tests make network namespaces: run them as root";
    net_ = std::make_unique<NetLab>("hxmh", kHosts);
    ASSERT_TRUE(net_->ok()) << "could not create the network namespaces (ip netns, veth, bridge)";
  }
  void start(const std::string& dir, const std::string& lab, int domain) {
    // Compute first (the scene loads for ~2 s), devices, then the workstation.
    for (const char* host : {"compute", "devices", "workstation"})
      launchers_[host] = net_->launch_host(host, lab, dir, domain, 400);
  }
  pid_t pid_of(const std::string& host) { return launchers_.at(host)->pid(); }
  /// Every host's hx launch still runs.
  bool launchers_running() {
    for (auto& [host, p] : launchers_)
      if (!p->running()) return false;
    return true;
  }
  /// Waits for the whole lab, seen from `host`; stops early when a launcher ended.
  bool wait_for_lab(const std::string& dir, const std::string& host, int domain,
                    std::map<std::string, YAML::Node>& s) {
    return wait_until([&] { return !launchers_running() || all_running(s = status_on(pid_of(host), dir, host, domain)); },
                      60.0) &&
           launchers_running();
  }
  void stop_all(const std::string& dir) {
    for (auto& [host, p] : launchers_) p->signal(SIGINT);
    for (auto& [host, p] : launchers_) EXPECT_EQ(p->wait(std::chrono::seconds(20)), 0) << read_file(dir + "/" + host + ".log");
  }
  /// Crashes: each compute component in turn, kill -9 (defined below).
  void crash_each_compute_component(pid_t ws, const std::string& dir, int domain, std::vector<Crash>& crashes);
  std::unique_ptr<NetLab> net_;
  std::map<std::string, std::unique_ptr<ChildProcess>> launchers_;
};

std::string describe(const std::map<std::string, YAML::Node>& s) {
  std::string out = "components seen:";
  for (const auto& [name, c] : s)
    out += " " + name + " (" + c["host"].as<std::string>() + ", " + c["state"].as<std::string>() + ")";
  return out;
}

/// `hx topics` on `host` lists every topic of the lab with a writer.
void expect_every_topic(pid_t launcher, const std::string& dir, const std::string& host, int domain) {
  std::string out;
  std::vector<std::string> missing;
  wait_until(
      [&] {
        out = run_capture(on_host(launcher, dir, host,
                                  binary_dir() + "/hx topics --domain " + std::to_string(domain) + " 2>&1"));
        missing.clear();
        for (const std::string& t : kLabTopics)
          if (!std::regex_search(out, std::regex("(^|\n)" + t + " +\\S+ +\\S+ +[1-9]"))) missing.push_back(t);
        return missing.empty();
      },
      15.0);
  std::string names;
  for (const std::string& t : missing) names += t + " ";
  EXPECT_TRUE(missing.empty()) << "hx topics on " << host << " misses " << names << "\n" << out;
}

/// Crashes: each compute component in turn, kill -9; each restarted
/// within 1 s, the loops resuming by themselves.
void MultiHost::crash_each_compute_component(pid_t ws, const std::string& dir, int domain, std::vector<Crash>& crashes) {
  std::map<std::string, YAML::Node> s;
  for (const char* c : {"tension_solver", "scene_service", "lookup_service"}) {
    // Every component, running (one `hx status` may miss one on a loaded host, or see it restarting).
    ASSERT_TRUE(wait_for_lab(dir, "workstation", domain, s)) << describe(s);
    ASSERT_TRUE(s.count(c));
    const pid_t pid = s[c]["pid"].as<pid_t>();
    const double accepted_cable = accepted_on(ws, dir, "workstation", domain, "hx/cable/a/state");
    const double accepted_glove = accepted_on(ws, dir, "workstation", domain, "hx/glove/right/state");
    ASSERT_GT(accepted_cable, 0);
    ASSERT_GT(accepted_glove, 0);
    const int64_t killed_ns = realtime_ns();
    ASSERT_EQ(kill(pid, SIGKILL), 0);
    std::smatch m;
    std::string log;
    EXPECT_TRUE(wait_until(
        [&] {
          log = read_file(dir + "/compute.log");
          return std::regex_search(log, m, std::regex(std::string("restarted ") + c +
                                                      R"( \(pid \d+, restart 1, (\d+) ms after it ended\))"));
        },
        10.0))
        << log;
    const std::string restarted_ms = m.size() > 1 ? m[1].str() : "?";
    if (m.size() > 1) {
      EXPECT_LE(std::stoi(restarted_ms), 1000) << c << " restarted more than 1 s after it ended";
    }
    // The loops resume by themselves, the gateways the same processes.
    EXPECT_TRUE(wait_until(
        [&] {
          return accepted_on(ws, dir, "workstation", domain, "hx/cable/a/state") > accepted_cable + 2000 &&
                 accepted_on(ws, dir, "workstation", domain, "hx/glove/right/state") > accepted_glove + 30;
        },
        30.0))
        << "the loops did not resume after " << c << " was killed";
    crashes.push_back({c, killed_ns, restarted_ms});
  }
}

/// Loop latency across hosts: the gateways time state k -> the command
/// answering k on their own clock (1 s windows of hx status), printed.
void report_latencies(pid_t ws, const std::string& dir, int domain) {
  std::map<std::string, std::vector<double>> latency;
  for (int i = 0; i < 6; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    const auto now = status_on(ws, dir, "workstation", domain);
    if (!now.count("cable_gateway") || !now.count("dexmo_gateway")) continue;
    // A non-finite value (hx status writes "nan") is left out of the medians.
    auto keep = [&](const std::string& name, double value) {
      if (std::isfinite(value)) latency[name].push_back(value);
    };
    for (const char* v : {"answer_latency_p50_us", "answer_latency_p99_us", "haptic_latency_p50_us",
                          "haptic_latency_p99_us", "stale_permille"})
      keep(std::string("cable ") + v, value_of(now.at("cable_gateway"), v));
    for (const char* v : {"answer_latency_p50_us", "answer_latency_p99_us"})
      keep(std::string("glove ") + v, value_of(now.at("dexmo_gateway"), v));
  }
  for (const auto& [name, values] : latency)
    std::printf("[multihost] across hosts, %s: median of %zu windows %.0f (max %.0f)\n", name.c_str(), values.size(),
                median(values), values.empty() ? NAN : *std::max_element(values.begin(), values.end()));
}

/// Third parties on the workstation: the tools, and a plain Fast DDS client
/// that knows only the host addresses.
void check_third_parties(pid_t ws, const std::string& dir, int domain) {
  expect_every_topic(ws, dir, "workstation", domain);
  int code = -1;
  std::string out = run_capture(on_host(ws, dir, "workstation",
                                        binary_dir() + "/hx echo hx/cable/a/command -n 3 --json --domain " +
                                            std::to_string(domain) + " 2>&1"),
                                &code);
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("\"source\":\"tension_solver\""), std::string::npos) << out;
  out = run_capture(on_host(ws, dir, "workstation",
                            binary_dir() + "/hx echo hx/glove/right/state -n 3 --json --domain " + std::to_string(domain) +
                                " 2>&1"),
                    &code);
  EXPECT_EQ(code, 0) << out;
  out = run_capture("nsenter -t " + std::to_string(ws) + " -n env -u FASTRTPS_DEFAULT_PROFILES_FILE " + binary_dir() +
                        "/hx_peer_client --domain " + std::to_string(domain) +
                        " --peers 10.88.0.11,10.88.0.12,10.88.0.13 --seconds 4 2>&1",
                    &code);
  EXPECT_EQ(code, 0) << out;
  std::printf("[multihost] third party on the workstation (simple discovery): %s", out.c_str());
}

/// The recorder killed: restarted, into a new file; the first is kept.
void kill_the_recorder(pid_t ws, const std::string& dir, int domain, const std::string& recordings) {
  const auto before = status_on(ws, dir, "workstation", domain);
  ASSERT_TRUE(before.count("recorder"));
  ASSERT_EQ(kill(before.at("recorder")["pid"].as<pid_t>(), SIGKILL), 0);
  EXPECT_TRUE(wait_until(
      [&] {
        std::size_t files = 0;
        for (const auto& e : std::filesystem::directory_iterator(recordings)) files += e.path().extension() == ".mcap";
        return files == 2;
      },
      10.0))
      << "the restarted recorder writes a second file next to the first";
}

/// The workstation's second recording (the partition and the crashes):
/// its silences, the safety bounds over every state, and the outages' times
/// from the gateways' own stamps.
void check_second_recording(const std::string& recordings, int64_t cut_ns, int64_t healed_ns,
                            const std::vector<Crash>& crashes) {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(recordings))
    if (e.path().extension() == ".mcap") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 2u);
  int code = -1;
  std::string out = run_capture(binary_dir() + "/hx info " + files[1] + " 2>&1", &code);
  EXPECT_EQ(code, 0) << out;
  std::printf("[multihost] hx info of the workstation's recording:\n%s", out.c_str());
  out = run_capture(binary_dir() + "/hx info --json " + files[1] + " 2>&1", &code);
  const YAML::Node info = YAML::Load(out);
  std::map<std::string, YAML::Node> topics;
  for (const YAML::Node& t : info["topics"]) topics[t["topic"].as<std::string>()] = t;
  // Compute's 1 kHz command stream stopped (no states came in) for the cut,
  // and the recorder says so: silences, one at least ~5 s long.
  ASSERT_TRUE(topics.count("hx/cable/a/command")) << out;
  EXPECT_GE(topics["hx/cable/a/command"]["silences"].as<int>(), 1) << out;
  EXPECT_GE(topics["hx/cable/a/command"]["longest_silence_ms"].as<int>(), 4500) << out;
  // The devices' streams went on: the workstation saw them throughout (a
  // stall of this shared host may still show as a shorter silence).
  EXPECT_LT(topics["hx/cable/a/state"]["longest_silence_ms"].as<int>(), 4500) << out;
  EXPECT_LT(topics["hx/glove/right/state"]["longest_silence_ms"].as<int>(), 4500) << out;
  const std::string first = run_capture(binary_dir() + "/hx info " + files[0] + " 2>&1", &code);
  EXPECT_NE(first.find("recovered"), std::string::npos) << "the killed recorder's file is kept and readable\n" << first;

  const double tmin = YAML::LoadFile(source_dir() + "/config/cable/platform.yaml")["tension"]["min_n"].as<double>();
  const Recording rec = read_recording(files[1], tmin);
  ASSERT_GT(rec.cable.size(), 10000u);
  ASSERT_GT(rec.glove.size(), 1000u);
  // The safety bounds, over every state of the recording.
  const SafetyCheck cable = check_safety(rec.cable, 15'000'000);   // timeout 5 ms + 10 ms
  const SafetyCheck glove = check_safety(rec.glove, 110'000'000);  // 100 ms + one period (10 ms)
  std::printf("[multihost] cable: %llu states beyond 15 ms of their last command, %llu not at Tmin\n",
              static_cast<unsigned long long>(cable.beyond_bound), static_cast<unsigned long long>(cable.unsafe));
  std::printf("[multihost] glove: %llu states beyond 110 ms of their last command, %llu not safe\n",
              static_cast<unsigned long long>(glove.beyond_bound), static_cast<unsigned long long>(glove.unsafe));
  EXPECT_GT(cable.beyond_bound, 1000u) << "the partition left the cable gateway without commands: the check ran";
  EXPECT_GT(glove.beyond_bound, 100u);
  EXPECT_EQ(cable.unsafe, 0u) << cable.first_unsafe;
  EXPECT_EQ(glove.unsafe, 0u) << glove.first_unsafe;

  // Times, from the gateways' own stamps.
  auto report = [](const std::string& what, const char* device, const Outage& o) {
    if (std::isnan(o.last_command_ms)) {
      std::printf("[multihost] %s: %s had no command timeout (its commands went on)\n", what.c_str(), device);
      return;
    }
    if (!o.went_safe) {
      std::printf("[multihost] %s: %s timed out after its command at %+.1f ms; commands again at %.0f ms, before the "
                  "ramp to the safe state ended\n",
                  what.c_str(), device, o.last_command_ms, o.resumed_ms);
      return;
    }
    std::printf("[multihost] %s: %s last command at %+.1f ms, safe %.1f ms after it, commands again at %.0f ms\n",
                what.c_str(), device, o.last_command_ms, o.safe_after_command_ms, o.resumed_ms);
  };
  const Outage cut_cable = outage(rec.cable, cut_ns, healed_ns);
  const Outage cut_glove = outage(rec.glove, cut_ns, healed_ns);
  report("partition", "cable gateway", cut_cable);
  report("partition", "dexmo gateway", cut_glove);
  ASSERT_TRUE(cut_cable.went_safe && cut_glove.went_safe);
  EXPECT_LE(cut_cable.safe_after_command_ms, 15.0);
  EXPECT_LE(cut_glove.safe_after_command_ms, 110.0);
  // Resumed within 2 s of the heal.
  const double healed_ms = 1e-6 * static_cast<double>(healed_ns - cut_ns);
  std::printf("[multihost] partition healed at %.0f ms: cable resumed %.0f ms, glove %.0f ms after it\n", healed_ms,
              cut_cable.resumed_ms - healed_ms, cut_glove.resumed_ms - healed_ms);
  EXPECT_LE(cut_cable.resumed_ms - healed_ms, 2000.0);
  EXPECT_LE(cut_glove.resumed_ms - healed_ms, 2000.0);
  for (const Crash& c : crashes) {
    std::printf("[multihost] kill -9 %s: restarted %s ms after it ended\n", c.component.c_str(), c.restarted_ms.c_str());
    report("kill -9 " + c.component, "cable gateway", outage(rec.cable, c.killed_ns, c.killed_ns + 5'000'000'000));
    report("kill -9 " + c.component, "dexmo gateway", outage(rec.glove, c.killed_ns, c.killed_ns + 5'000'000'000));
  }
}

TEST_F(MultiHost, LabAcrossHostsSurvivesAPartitionAndCrashes) {
  constexpr int kDomain = 130;
  const std::string dir = scratch_dir("multihost_simple");
  const std::string lab = write_lab(dir, "  mode: simple\n");
  start(dir, lab, kDomain);
  const pid_t ws = pid_of("workstation");
  std::map<std::string, YAML::Node> s;
  ASSERT_TRUE(wait_for_lab(dir, "workstation", kDomain, s))
      << describe(s) << "\n" << read_file(dir + "/compute.log") << read_file(dir + "/devices.log") << read_file(dir + "/workstation.log");
  for (const char* c : {"cable_gateway", "dexmo_gateway"}) EXPECT_EQ(s[c]["host"].as<std::string>(), "devices");
  for (const char* c : {"frames", "scene_service", "tension_solver", "lookup_service"})
    EXPECT_EQ(s[c]["host"].as<std::string>(), "compute");
  EXPECT_EQ(s["recorder"]["host"].as<std::string>(), "workstation");
  report_latencies(ws, dir, kDomain);
  check_third_parties(ws, dir, kDomain);
  const std::string recordings = dir + "/recordings";
  kill_the_recorder(ws, dir, kDomain, recordings);
  if (HasFatalFailure()) return;
  // Partition: devices <-> compute, 5 s.
  std::map<std::string, pid_t> pids;
  // Every component, running (one `hx status` may miss one on a loaded host, or see it restarting).
  ASSERT_TRUE(wait_for_lab(dir, "workstation", kDomain, s)) << describe(s);
  for (const std::string& c : kComponents) pids[c] = s[c]["pid"].as<pid_t>();
  const int64_t cut_ns = realtime_ns();
  EXPECT_TRUE(net_->cut("devices", "compute", true));
  std::this_thread::sleep_for(std::chrono::seconds(5));
  EXPECT_TRUE(net_->cut("devices", "compute", false));
  const int64_t healed_ns = realtime_ns();
  std::this_thread::sleep_for(std::chrono::seconds(4));
  // Every component, running (one `hx status` may miss one on a loaded host, or see it restarting).
  ASSERT_TRUE(wait_for_lab(dir, "workstation", kDomain, s)) << describe(s);
  for (const std::string& c : kComponents) {
    ASSERT_TRUE(s.count(c)) << c << " is gone after the partition";
    EXPECT_EQ(s[c]["pid"].as<pid_t>(), pids[c]) << c << " was restarted by the partition";
  }

  std::vector<Crash> crashes;
  crash_each_compute_component(ws, dir, kDomain, crashes);
  if (HasFatalFailure()) return;
  // Every component, running (one `hx status` may miss one on a loaded host, or see it restarting).
  ASSERT_TRUE(wait_for_lab(dir, "workstation", kDomain, s)) << describe(s);
  EXPECT_EQ(s["cable_gateway"]["pid"].as<pid_t>(), pids["cable_gateway"]);
  EXPECT_EQ(s["dexmo_gateway"]["pid"].as<pid_t>(), pids["dexmo_gateway"]);
  for (const char* c : {"tension_solver", "scene_service", "lookup_service"}) EXPECT_EQ(value_of(s[c], "restarts"), 1.0);
  EXPECT_EQ(value_of(s["recorder"], "restarts"), 1.0);
  stop_all(dir);

  // Who lost and regained its peers during the partition (the nodes' logs).
  for (const char* host : {"devices", "compute"}) {
    std::istringstream log(read_file(dir + "/" + host + ".log"));
    int lines = 0;
    for (std::string line; std::getline(log, line);)
      if ((line.find("no sample for") != std::string::npos || line.find("samples again") != std::string::npos ||
           line.find("lost") != std::string::npos) &&
          lines++ < 40)
        std::printf("[multihost] %s: %s\n", host, line.c_str());
  }

  check_second_recording(recordings, cut_ns, healed_ns, crashes);
}

TEST_F(MultiHost, DiscoveryServersServeTheToolsAndAThirdPartyAndSurviveAKill) {
  constexpr int kDomain = 131;
  const std::string dir = scratch_dir("multihost_server");
  const std::string lab = write_lab(dir, "  mode: server\n  servers: [compute, workstation]\n  port: 11811\n");
  start(dir, lab, kDomain);
  const pid_t ws = pid_of("workstation");
  std::map<std::string, YAML::Node> s;
  ASSERT_TRUE(wait_for_lab(dir, "workstation", kDomain, s))
      << describe(s) << "\n" << read_file(dir + "/compute.log") << read_file(dir + "/devices.log") << read_file(dir + "/workstation.log");
  // The compute host sees the whole lab too (a server's own host's clients).
  std::map<std::string, YAML::Node> from_compute;
  EXPECT_TRUE(wait_for_lab(dir, "compute", kDomain, from_compute))
      << "hx status on the compute host does not see the lab; " << describe(from_compute);
  expect_every_topic(ws, dir, "workstation", kDomain);
  int code = -1;
  // Up to 15 s for the writer (the default is 5: a clean-clone CI run on the
  // loaded 2-core machine once saw none within 5 s through the servers,
  // where the third-party client below matched in 1.5 s).
  std::string out = run_capture(on_host(ws, dir, "workstation",
                                        binary_dir() + "/hx echo hx/cable/a/state -n 3 --json --timeout 15 --domain " +
                                            std::to_string(kDomain) + " 2>&1"),
                                &code);
  EXPECT_EQ(code, 0) << out;
  out = run_capture("nsenter -t " + std::to_string(ws) + " -n env -u FASTRTPS_DEFAULT_PROFILES_FILE " + binary_dir() +
                        "/hx_peer_client --domain " + std::to_string(kDomain) +
                        " --servers 10.88.0.12:11811,10.88.0.13:11811 --seconds 4 2>&1",
                    &code);
  EXPECT_EQ(code, 0) << out;
  std::printf("[multihost] third party on the workstation (discovery servers): %s", out.c_str());

  // A discovery server killed: restarted (restart: always); the matched
  // loops never needed it.
  const double accepted = accepted_on(ws, dir, "workstation", kDomain, "hx/cable/a/state");
  ASSERT_GT(accepted, 0);
  const std::string server = run_capture("pgrep -f '^fast-discovery-server -i 0 -l 10.88.0.12'");
  ASSERT_FALSE(server.empty()) << "no discovery server 0 running";
  ASSERT_EQ(kill(std::stoi(server), SIGKILL), 0);
  std::smatch m;
  std::string log;
  EXPECT_TRUE(wait_until(
      [&] {
        log = read_file(dir + "/compute.log");
        return std::regex_search(log, m, std::regex(R"(restarted discovery_server_0 \(pid \d+, restart 1, (\d+) ms)"));
      },
      10.0))
      << log;
  if (m.size() > 1) std::printf("[multihost] kill -9 discovery_server_0: restarted %s ms after it ended\n", m[1].str().c_str());
  EXPECT_TRUE(wait_until(
      [&] { return accepted_on(ws, dir, "workstation", kDomain, "hx/cable/a/state") > accepted + 3000; },
      20.0));
  // A tool that joins now still finds the lab.
  expect_every_topic(pid_of("compute"), dir, "compute", kDomain);
  stop_all(dir);
}

}  // namespace
}  // namespace hx::test
