// Replay into a component under test (`hx replay --inputs-of NODE --compare
// TOPICS --lockstep`, docs/recording.md) between real processes, domains 88-89:
// - the platform loop (gateway, solver, demo environment) recorded from its
//   start, replayed into a fresh hx_tension_solver of the same build: every
//   command and every effector estimate equal within 1e-9, none unanswered;
// - replayed into a solver with --continuity --continuity-slack-n 0.5: the
//   diff reports the commands that changed, and only those: the test counts
//   them itself from a recording of the replayed solver, checks the solver's
//   estimates are untouched, and that no peak tension rose by more than the
//   slack (what the option trades).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "hx/cdr_decoder.h"
#include "hx/idl_text.h"
#include "hx/recorder/mcap_reader.h"
#include "support/child_process.h"

namespace hx::test {
namespace {

using recorder::McapReader;
using recorder::MessageView;
using recorder::ReadOrder;

constexpr int kLabDomain = 88, kReplayDomain = 89;

std::string hx_command(int domain, const std::string& args) {
  return "HX_DOMAIN=" + std::to_string(domain) + " " + binary_dir() + "/hx " + args;
}

// The tensions of each command in a file, by the state it answers.
std::map<uint64_t, std::vector<double>> tensions_by_state(const std::string& file) {
  static const IdlTypes types = IdlTypes::parse(all_idl());
  McapReader reader = McapReader::openFile(file);
  std::map<uint64_t, std::vector<double>> out;
  reader.readMessages(ReadOrder::kLogTime, [&](const MessageView& m) {
    if (m.channel->topic != "hx/cable/command") return true;
    const Value v = types.decode("hx::CableCommand", m.data, m.size);
    std::vector<double> t;
    for (const Value& x : v.find("tension_n")->items) t.push_back(x.real);
    out.emplace(v.find("cable_state_seq")->unsigned_integer, t);
    return true;
  });
  return out;
}

class ReplayIntoSolver : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(scratch_dir("replay_into_solver"));
    lab_ = new std::string(*dir_ + "/lab.mcap");
    // From the loop's start: the recorder first and the gateway (whose states
    // drive everything) last, so that the file holds every state the solver saw.
    ChildProcess recorder("hx_recorder",
                          {"-o", *lab_, "--topics", "hx/cable/state", "hx/cable/wrench_request", "hx/cable/command",
                           "hx/cable/effector", "--log-level", "warn"},
                          kLabDomain, *dir_ + "/recorder.log");
    ChildProcess solver("hx_tension_solver", {"--log-level", "warn"}, kLabDomain, *dir_ + "/solver.log");
    ChildProcess environment("hx_demo_environment", {"--log-level", "warn"}, kLabDomain, *dir_ + "/environment.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    ChildProcess gateway("hx_cable_gateway", {"--log-level", "warn"}, kLabDomain, *dir_ + "/gateway.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(5000));
    gateway.signal(SIGINT);
    gateway.wait(std::chrono::seconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    recorder.signal(SIGINT);
    recorded_ = recorder.wait(std::chrono::seconds(10)) == 0;
  }
  static void TearDownTestSuite() {
    delete lab_;
    delete dir_;
  }

  // Runs a solver with `solver_args` on the replay domain (and, with
  // `record_to`, a recorder of its commands), replays the lab into it and
  // returns hx replay's exit code; the report goes to `report`.
  static int replay_into(const std::vector<std::string>& solver_args, const std::string& name, YAML::Node& report,
                         std::string& output, const std::string& record_to = "") {
    std::vector<std::string> args = {"--log-level", "warn", "--wrench-budget-us", "20000", "--wrench-timeout-ms",
                                     "10000"};
    args.insert(args.end(), solver_args.begin(), solver_args.end());
    ChildProcess solver("hx_tension_solver", args, kReplayDomain, *dir_ + "/" + name + "_solver.log");
    std::unique_ptr<ChildProcess> recorder;
    if (!record_to.empty())
      recorder = std::make_unique<ChildProcess>(
          "hx_recorder", std::vector<std::string>{"-o", record_to, "--topics", "hx/cable/command", "--log-level", "warn"},
          kReplayDomain, *dir_ + "/" + name + "_recorder.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    const std::string json = *dir_ + "/" + name + ".json";
    int code = -1;
    output = run_capture(hx_command(kReplayDomain, "replay " + *lab_ +
                                                       " --inputs-of tension_solver --compare hx/cable/command "
                                                       "hx/cable/effector --lockstep --wait-timeout 10 --compare-report " +
                                                       json + " 2>&1"),
                         &code);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    if (recorder) {
      recorder->signal(SIGINT);
      recorder->wait(std::chrono::seconds(10));
    }
    report = YAML::LoadFile(json);
    return code;
  }

  static YAML::Node topic(const YAML::Node& report, const std::string& name) {
    for (const auto& t : report["topics"])
      if (t["topic"].as<std::string>() == name) return t;
    return YAML::Node();
  }

  static std::string* dir_;
  static std::string* lab_;
  static bool recorded_;
};
std::string* ReplayIntoSolver::dir_ = nullptr;
std::string* ReplayIntoSolver::lab_ = nullptr;
bool ReplayIntoSolver::recorded_ = false;

TEST_F(ReplayIntoSolver, TheSameBuildGivesEveryCommandAndEstimateWithinOneNanonewton) {
  ASSERT_TRUE(recorded_) << read_file(*dir_ + "/recorder.log");
  YAML::Node report;
  std::string output;
  const int code = replay_into({}, "same", report, output);
  std::printf("%s", output.c_str());
  EXPECT_EQ(code, 0) << output;
  EXPECT_EQ(report["triggers_unanswered"].as<uint64_t>(), 0u);
  for (const char* name : {"hx/cable/command", "hx/cable/effector"}) {
    const YAML::Node t = topic(report, name);
    ASSERT_TRUE(t) << name;
    EXPECT_GT(t["recorded"].as<uint64_t>(), 3000u) << name;  // 5 s at 1 kHz, on a loaded machine too
    EXPECT_EQ(t["matched"].as<uint64_t>(), t["recorded"].as<uint64_t>()) << name;
    EXPECT_EQ(t["mismatched"].as<uint64_t>(), 0u) << name;
    EXPECT_EQ(t["unanswered"].as<uint64_t>(), 0u) << name;
  }
  const YAML::Node worst = topic(report, "hx/cable/command")["worst"];
  for (int i = 0; i < 8; ++i)
    EXPECT_LE(worst["tension_n[" + std::to_string(i) + "]"].as<double>(), 1e-9) << "tension_n[" << i << "]";
}

TEST_F(ReplayIntoSolver, WithContinuityTheDiffReportsExactlyTheCommandsThatChanged) {
  ASSERT_TRUE(recorded_) << read_file(*dir_ + "/recorder.log");
  YAML::Node report;
  std::string output;
  const std::string replayed = *dir_ + "/continuity_outputs.mcap";
  const int code = replay_into({"--continuity", "--continuity-slack-n", "0.5"}, "continuity", report, output, replayed);
  std::printf("%s", output.c_str());
  EXPECT_EQ(code, 1) << "past the tolerance: " << output;
  EXPECT_NE(output.find("first mismatch"), std::string::npos) << output;
  // The estimates do not depend on the option.
  EXPECT_EQ(topic(report, "hx/cable/effector")["mismatched"].as<uint64_t>(), 0u);

  // The test's own count, from the two files.
  const auto recorded = tensions_by_state(*lab_);
  const auto got = tensions_by_state(replayed);
  uint64_t changed = 0, compared = 0;
  double worst = 0.0, peak_rise = 0.0;
  for (const auto& [seq, t] : recorded) {
    auto it = got.find(seq);
    if (it == got.end()) continue;
    ++compared;
    double diff = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) diff = std::max(diff, std::fabs(t[i] - it->second[i]));
    changed += diff > 1e-9;
    worst = std::max(worst, diff);
    peak_rise = std::max(peak_rise, *std::max_element(it->second.begin(), it->second.end()) -
                                        *std::max_element(t.begin(), t.end()));
  }
  const YAML::Node command = topic(report, "hx/cable/command");
  std::printf("continuity: %lu of %lu commands changed, largest change %.3f N, peak tension rise at most %.3f N\n",
              changed, compared, worst, peak_rise);
  EXPECT_EQ(compared, command["recorded"].as<uint64_t>());
  EXPECT_GT(changed, 0u);
  EXPECT_EQ(command["mismatched"].as<uint64_t>(), changed);
  double reported = 0.0;
  for (int i = 0; i < 8; ++i) reported = std::max(reported, command["worst"]["tension_n[" + std::to_string(i) + "]"].as<double>());
  EXPECT_DOUBLE_EQ(reported, worst);
  EXPECT_LE(peak_rise, 0.5 + 1e-6) << "the slack bounds what the option gives up";
}

}  // namespace
}  // namespace hx::test
