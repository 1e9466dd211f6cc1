// Replay into a component under test (`hx replay --inputs-of NODE --compare
// TOPICS --lockstep`, docs/recording.md) between real processes, domains 88-89:
// - the platform loop (gateway, solver, demo environment) recorded from its
//   start, replayed into a fresh hx_tension_solver of the same build: every
//   command and every effector estimate equal within 1e-9, none unanswered;
// - replayed into a solver with --continuity --continuity-slack-n 0.5: the
//   diff reports the commands that changed, and only those: the test counts
//   them itself from a recording of the replayed solver, checks the solver's
//   estimates are untouched, and that no peak tension rose by more than the
//   slack (what the option trades);
// - the glove loop (analytic scene, lookup service, glove gateway) recorded
//   from its start, replayed into the same lookup build: every command and
//   frame equal; into a lookup with refinement: exact (F re-evaluated in
//   the hit segment): only the targets move, each by less than one segment,
//   and the frames stay equal;
// - two platforms recorded in one file, replayed into platform a's solver
//   alone: every one of a's commands and estimates, none of b's inputs.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>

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

// The tensions of each command in a file, by the state it answers.
std::map<uint64_t, std::vector<double>> tensions_by_state(const std::string& file) {
  static const IdlTypes types = IdlTypes::parse(all_idl());
  McapReader reader = McapReader::openFile(file);
  std::map<uint64_t, std::vector<double>> out;
  reader.readMessages(ReadOrder::kLogTime, [&](const MessageView& m) {
    if (m.channel->topic != "hx/cable/a/command") return true;
    const Value v = types.decode("hx::CableCommand", m.data, m.size);
    std::vector<double> t;
    for (const Value& x : v.find("tension_n")->items) t.push_back(x.real);
    out.emplace(v.find("cable_state_seq")->unsigned_integer, t);
    return true;
  });
  return out;
}

// The lowest `field` (an unsigned integer, header.seq by default) of `topic` in a file (0: none).
uint64_t first_seq(const std::string& file, const std::string& topic, const std::string& field = "header.seq") {
  static const IdlTypes types = IdlTypes::parse(all_idl());
  McapReader reader = McapReader::openFile(file);
  uint64_t first = 0;
  reader.readMessages(ReadOrder::kLogTime, [&](const MessageView& m) {
    if (m.channel->topic != topic || !m.schema) return true;
    const uint64_t seq = types.decode(m.schema->name, m.data, m.size).find(field)->unsigned_integer;
    if (first == 0 || seq < first) first = seq;
    return true;
  });
  return first;
}

// The header.seq values of `topic` in a file that are missing between its
// first and last.
uint64_t seq_gaps(const std::string& file, const std::string& topic) {
  static const IdlTypes types = IdlTypes::parse(all_idl());
  McapReader reader = McapReader::openFile(file);
  std::set<uint64_t> seen;
  reader.readMessages(ReadOrder::kLogTime, [&](const MessageView& m) {
    if (m.channel->topic == topic && m.schema)
      seen.insert(types.decode(m.schema->name, m.data, m.size).find("header.seq")->unsigned_integer);
    return true;
  });
  return seen.empty() ? 0 : *seen.rbegin() - *seen.begin() + 1 - seen.size();
}

// A process of the recorded lab: its program and arguments; `log` names its
// log file (default: the program's name).
struct LabNode {
  std::string program;
  std::vector<std::string> args = {};
  std::string log = "";
};

// Records `topics` of a loop: the recorder and `nodes` first, then `drivers`
// (whose samples drive the loop) 1.5 s later, for `run_ms`. True when the
// recorder closed the file. With `driver_topic`, the file must hold the
// driver's first sample (seq 1): a recorder that matched the driver's writer
// only after its first samples (discovery on a loaded machine; CI saw 6
// states missing) leaves the component's history before them out of the
// file, and a replay cannot be bit-exact then (docs/recording.md): such a
// recording is made again, up to three times. With `whole`, so is one that
// lost any of the driver's samples on the way (seq gaps: a loaded machine),
// up to five times (two platforms' discovery took 40-60 ms at a load of 15).
bool record_from_the_start(const std::string& dir, const std::string& file, const std::vector<std::string>& topics,
                           const std::vector<LabNode>& nodes, const std::vector<LabNode>& drivers, int run_ms,
                           const std::string& driver_topic = "", bool whole = false) {
  auto start = [&](const LabNode& n) {
    std::vector<std::string> argv = {"--log-level", "warn"};
    argv.insert(argv.end(), n.args.begin(), n.args.end());
    return std::make_unique<ChildProcess>(n.program, argv, kLabDomain,
                                          dir + "/" + (n.log.empty() ? n.program : n.log) + ".log");
  };
  for (int attempt = 1; attempt <= (whole ? 5 : 3); ++attempt) {
    std::remove(file.c_str());
    std::vector<std::string> args = {"-o", file, "--log-level", "warn", "--topics"};
    args.insert(args.end(), topics.begin(), topics.end());
    ChildProcess recorder("hx_recorder", args, kLabDomain, dir + "/recorder.log");
    std::vector<std::unique_ptr<ChildProcess>> running;
    for (const LabNode& n : nodes) running.push_back(start(n));
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    // One driver at a time: a gateway starting beside another on 2 cores
    // matched the recorder ~30 ms after its first state, every time.
    std::vector<std::unique_ptr<ChildProcess>> driving;
    for (const LabNode& n : drivers) {
      if (!driving.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(500));
      driving.push_back(start(n));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(run_ms));
    for (auto& d : driving) d->signal(SIGINT);
    for (auto& d : driving) d->wait(std::chrono::seconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    recorder.signal(SIGINT);
    if (recorder.wait(std::chrono::seconds(10)) != 0) return false;
    if (driver_topic.empty()) return true;
    const uint64_t first = first_seq(file, driver_topic);
    const uint64_t lost = whole ? seq_gaps(file, driver_topic) : 0;
    if (first == 1 && lost == 0) return true;
    if (first != 1)
      std::printf("recording %d: the recorder missed the first %llu samples of %s (it matched the writer late): "
                  "recording again\n",
                  attempt, static_cast<unsigned long long>(first == 0 ? 0 : first - 1), driver_topic.c_str());
    else
      std::printf("recording %d: the recorder lost %llu samples of %s on the way (%s): recording again\n", attempt,
                  static_cast<unsigned long long>(lost), driver_topic.c_str(), read_file(dir + "/recorder.log").c_str());
  }
  return false;
}

// One replay of `file` into a fresh `program` on the replay domain, in
// lockstep, comparing `compare`; with `record_to`, a recorder of the node's
// outputs runs beside it. Returns hx replay's exit code; the JSON report goes
// to `report`, its text to `output`.
struct ReplayInto {
  std::string dir, file, name, program;
  std::vector<std::string> args;
  std::string inputs_of, compare, record_to, record_topic;
  std::string replay_args = "";  // more hx replay options
};
int replay_into_node(const ReplayInto& r, YAML::Node& report, std::string& output) {
  std::vector<std::string> args = {"--log-level", "warn"};
  args.insert(args.end(), r.args.begin(), r.args.end());
  ChildProcess node(r.program, args, kReplayDomain, r.dir + "/" + r.name + "_node.log");
  std::unique_ptr<ChildProcess> recorder;
  if (!r.record_to.empty())
    recorder = std::make_unique<ChildProcess>(
        "hx_recorder", std::vector<std::string>{"-o", r.record_to, "--topics", r.record_topic, "--log-level", "warn"},
        kReplayDomain, r.dir + "/" + r.name + "_recorder.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const std::string json = r.dir + "/" + r.name + ".json";
  int code = -1;
  output = run_capture(hx_command(kReplayDomain, "replay " + r.file + " --inputs-of " + r.inputs_of + " --compare " +
                                                     r.compare + " --lockstep --wait-timeout 10 --compare-report " +
                                                     json + " " + r.replay_args + " 2>&1"),
                       &code);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  if (recorder) {
    recorder->signal(SIGINT);
    recorder->wait(std::chrono::seconds(10));
  }
  report = YAML::LoadFile(json);
  return code;
}

YAML::Node topic_of(const YAML::Node& report, const std::string& name) {
  for (const auto& t : report["topics"])
    if (t["topic"].as<std::string>() == name) return t;
  return YAML::Node();
}

// Every input answered, and each of platform a's recorded commands and
// estimates matched by the replayed solver's (at least `min_recorded`).
void expect_every_answer_equal(const YAML::Node& report, uint64_t min_recorded) {
  EXPECT_EQ(report["triggers_unanswered"].as<uint64_t>(), 0u);
  for (const char* name : {"hx/cable/a/command", "hx/cable/a/effector"}) {
    const YAML::Node t = topic_of(report, name);
    ASSERT_TRUE(t) << name;
    EXPECT_GT(t["recorded"].as<uint64_t>(), min_recorded) << name;
    EXPECT_EQ(t["matched"].as<uint64_t>(), t["recorded"].as<uint64_t>()) << name;
    EXPECT_EQ(t["mismatched"].as<uint64_t>(), 0u) << name;
    EXPECT_EQ(t["unanswered"].as<uint64_t>(), 0u) << name;
  }
}

class ReplayIntoSolver : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(scratch_dir("replay_into_solver"));
    lab_ = new std::string(*dir_ + "/lab.mcap");
    // The file holds every state from the first. The original solver's
    // free-space timeout is the replayed one's: a 20 ms silence of the
    // environment on a loaded machine (CI saw one at state 1091) made it
    // command zero wrench once, a timing no replay reproduces.
    recorded_ = record_from_the_start(*dir_, *lab_,
                                      {"hx/cable/a/state", "hx/cable/a/wrench_request", "hx/cable/a/command", "hx/cable/a/effector"},
                                      {{"hx_tension_solver", {"--wrench-timeout-ms", "10000"}}, {"hx_demo_environment"}},
                                      {{"hx_cable_gateway"}}, 5000,
                                      "hx/cable/a/state");
    // The solver may have matched the gateway's writer after its first
    // states (discovery; 2 of 3 recordings on an idle machine, the first
    // estimate answering state 9 and 55, CI saw 64): it never saw them, so
    // the replay starts where its answers do.
    first_answer_ = first_seq(*lab_, "hx/cable/a/effector", "cable_state_seq");
    std::printf("the solver's first estimate answers state %llu%s\n", static_cast<unsigned long long>(first_answer_),
                first_answer_ > 1 ? ": replayed with --from-first-answer" : "");
  }
  static void TearDownTestSuite() {
    delete lab_;
    delete dir_;
  }

  // Replays the lab into a solver with `solver_args` (and, with `record_to`,
  // records its commands); returns hx replay's exit code.
  static int replay_into(const std::vector<std::string>& solver_args, const std::string& name, YAML::Node& report,
                         std::string& output, const std::string& record_to = "") {
    std::vector<std::string> args = {"--wrench-budget-us", "100000", "--wrench-timeout-ms", "10000"};
    args.insert(args.end(), solver_args.begin(), solver_args.end());
    return replay_into_node({*dir_, *lab_, name, "hx_tension_solver", args, "tension_solver",
                             "hx/cable/a/command hx/cable/a/effector", record_to, "hx/cable/a/command",
                             first_answer_ > 1 ? "--from-first-answer" : ""},
                            report, output);
  }

  static std::string* dir_;
  static std::string* lab_;
  static bool recorded_;
  static uint64_t first_answer_;
};
uint64_t ReplayIntoSolver::first_answer_ = 1;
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
  expect_every_answer_equal(report, 3000);  // 5 s at 1 kHz, on a loaded machine too
  const YAML::Node worst = topic_of(report, "hx/cable/a/command")["worst"];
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
  EXPECT_EQ(topic_of(report, "hx/cable/a/effector")["mismatched"].as<uint64_t>(), 0u);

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
  const YAML::Node command = topic_of(report, "hx/cable/a/command");
  std::printf("continuity: %lu of %lu commands changed, largest change %.3f N, peak tension rise at most %.3f N\n",
              changed, compared, worst, peak_rise);
  // The test's recorder may lose a best-effort sample under load: what it
  // did not get is the only slack in the count.
  const uint64_t lost = command["recorded"].as<uint64_t>() - compared;
  EXPECT_LE(lost, compared / 100) << "the test's own recording lost too much to check the count";
  EXPECT_GT(changed, 0u);
  EXPECT_GE(command["mismatched"].as<uint64_t>(), changed);
  EXPECT_LE(command["mismatched"].as<uint64_t>(), changed + lost);
  double reported = 0.0;
  for (int i = 0; i < 8; ++i) reported = std::max(reported, command["worst"]["tension_n[" + std::to_string(i) + "]"].as<double>());
  if (lost == 0) {
    EXPECT_DOUBLE_EQ(reported, worst);
  }
  EXPECT_GE(reported, worst);
  EXPECT_LE(peak_rise, 0.5 + 1e-6) << "the slack bounds what the option gives up";
}

// --from-first-answer skips inputs by their recorded answers: without
// --lockstep there are none to go by, and hx replay says so before sending.
TEST_F(ReplayIntoSolver, FromFirstAnswerWithoutLockstepIsRefused) {
  ASSERT_TRUE(recorded_) << read_file(*dir_ + "/recorder.log");
  int code = -1;
  const std::string out = run_capture(
      hx_command(kReplayDomain, "replay " + *lab_ + " --inputs-of tension_solver --compare hx/cable/a/command "
                                "--from-first-answer 2>&1"),
      &code);
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("--from-first-answer needs --lockstep"), std::string::npos) << out;
  EXPECT_EQ(out.find("messages on"), std::string::npos) << "nothing is sent: " << out;
}

// The environment of the same recording: no guided input, the estimates are
// the trigger and each request echoes one.
TEST_F(ReplayIntoSolver, TheDemoEnvironmentAnswersEveryRecordedEstimateAlike) {
  ASSERT_TRUE(recorded_) << read_file(*dir_ + "/recorder.log");
  YAML::Node report;
  std::string output;
  const int code = replay_into_node(
      {*dir_, *lab_, "environment", "hx_demo_environment", {}, "demo_environment", "hx/cable/a/wrench_request", "", ""},
      report, output);
  std::printf("%s", output.c_str());
  EXPECT_EQ(code, 0) << output;
  const YAML::Node t = topic_of(report, "hx/cable/a/wrench_request");
  EXPECT_GT(t["recorded"].as<uint64_t>(), 3000u);
  EXPECT_EQ(t["matched"].as<uint64_t>(), t["recorded"].as<uint64_t>());
  EXPECT_EQ(t["unanswered"].as<uint64_t>(), 0u);
}

// ---------------------------------------------------------------------------
// Replay per device (issue 23): two platforms, a and b, each with its
// solver, environment and gateway, recorded in one file; the file replayed
// into a fresh solver of platform a (`--inputs-of tension_solver --platform
// a`) gives every one of a's recorded commands and estimates, and none of
// b's inputs is sent. The recorder opens its readers of the named topics
// at start-up (hx_recorder, "open_contract_topics"), so that a's first
// states are in the file: opened on discovery, it missed 115-226 of them
// beside two platforms.
std::vector<std::string> platform_topics(const std::vector<std::string>& platforms) {
  std::vector<std::string> topics;
  for (const std::string& p : platforms)
    for (const char* t : {"state", "wrench_request", "command", "effector"}) topics.push_back("hx/cable/" + p + "/" + t);
  return topics;
}

TEST(ReplayIntoOnePlatformOfTwo, ASolverOfPlatformAGivesEveryOneOfAsCommandsAndEstimates) {
  const std::string dir = scratch_dir("replay_into_platform_a");
  const std::string lab = dir + "/two_platforms.mcap";
  std::vector<LabNode> nodes, gateways;
  for (const std::string p : {"a", "b"}) {
    // The original solvers' free-space timeout as long as the replayed
    // one's: this lab's environments are always live, and a 20 ms silence
    // of one on a loaded machine (a command for zero wrench) is a timing of
    // the host no replay reproduces (docs/recording.md).
    nodes.push_back({"hx_tension_solver", {"--platform", p, "--wrench-timeout-ms", "10000"}, "solver_" + p});
    nodes.push_back({"hx_demo_environment", {"--platform", p}, "environment_" + p});
    gateways.push_back({"hx_cable_gateway", {"--platform", p}, "gateway_" + p});
  }
  ASSERT_TRUE(record_from_the_start(dir, lab, platform_topics({"a", "b"}), nodes, gateways, 4000, "hx/cable/a/state",
                                    true))
      << read_file(dir + "/recorder.log");
  const uint64_t first_answer = first_seq(lab, "hx/cable/a/effector", "cable_state_seq");
  std::printf("a's states: %llu missing in the file; b's: %llu; a's solver's first estimate answers state %llu\n",
              static_cast<unsigned long long>(seq_gaps(lab, "hx/cable/a/state")),
              static_cast<unsigned long long>(seq_gaps(lab, "hx/cable/b/state")),
              static_cast<unsigned long long>(first_answer));
  ASSERT_GT(first_seq(lab, "hx/cable/b/command", "cable_state_seq"), 0u) << "both platforms are in the file";
  // A state the recorder lost leaves the solver's history (its velocity
  // filter) out of the file, and the replay inexact after it.
  ASSERT_EQ(seq_gaps(lab, "hx/cable/a/state"), 0u) << "the recorder lost some of a's states";

  YAML::Node report;
  std::string output;
  const int code = replay_into_node(
      {dir, lab, "platform_a", "hx_tension_solver",
       {"--platform", "a", "--wrench-budget-us", "100000", "--wrench-timeout-ms", "10000"}, "tension_solver",
       "hx/cable/a/command hx/cable/a/effector", "", "",
       std::string("--platform a") + (first_answer > 1 ? " --from-first-answer" : "")},
      report, output);
  std::printf("%s", output.c_str());
  EXPECT_EQ(code, 0) << output;
  expect_every_answer_equal(report, 2000);  // 4 s at 1 kHz, on a loaded machine too
  for (const auto& t : report["topics"])
    EXPECT_EQ(t["topic"].as<std::string>().rfind("hx/cable/a/", 0), 0u) << "only a's answers are compared";
  EXPECT_EQ(output.find("hx/cable/b/"), std::string::npos) << "none of b's inputs is replayed: " << output;
}

// ---------------------------------------------------------------------------
class ReplayIntoLookup : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(scratch_dir("replay_into_lookup"));
    lab_ = new std::string(*dir_ + "/glove.mcap");
    // The simulated wearer closes the hand in the 6 s.
    recorded_ = record_from_the_start(
        *dir_, *lab_, {"hx/glove/right/state", "hx/scene/right/curve_hits", "hx/frames/static", "hx/glove/right/command", "hx/lookup/right/frames"},
        {{"hx_analytic_scene"}, {"hx_lookup_service"}}, {{"hx_dexmo_gateway"}}, 6000);
  }
  static void TearDownTestSuite() {
    delete lab_;
    delete dir_;
  }
  static int replay_into(const std::vector<std::string>& lookup_args, const std::string& name, YAML::Node& report,
                         std::string& output) {
    std::vector<std::string> args = {"--every-state", "--answer-timeout-ms", "250"};
    args.insert(args.end(), lookup_args.begin(), lookup_args.end());
    return replay_into_node({*dir_, *lab_, name, "hx_lookup_service", args, "lookup_service",
                             "hx/glove/right/command hx/lookup/right/frames", "", ""},
                            report, output);
  }
  static std::string* dir_;
  static std::string* lab_;
  static bool recorded_;
};
std::string* ReplayIntoLookup::dir_ = nullptr;
std::string* ReplayIntoLookup::lab_ = nullptr;
bool ReplayIntoLookup::recorded_ = false;

TEST_F(ReplayIntoLookup, TheSameBuildGivesEveryCommandAndFrame) {
  ASSERT_TRUE(recorded_) << read_file(*dir_ + "/recorder.log");
  YAML::Node report;
  std::string output;
  const int code = replay_into({}, "same", report, output);
  std::printf("%s", output.c_str());
  EXPECT_EQ(code, 0) << output;
  for (const char* name : {"hx/glove/right/command", "hx/lookup/right/frames"}) {
    const YAML::Node t = topic_of(report, name);
    ASSERT_TRUE(t) << name;
    EXPECT_GT(t["recorded"].as<uint64_t>(), 120u) << name;  // 6 s at 100 Hz (30 Hz before issue 24)
    EXPECT_EQ(t["matched"].as<uint64_t>(), t["recorded"].as<uint64_t>()) << name;
    EXPECT_EQ(t["mismatched"].as<uint64_t>(), 0u) << name;
    EXPECT_EQ(t["unanswered"].as<uint64_t>(), 0u) << name;
    for (const auto& field : t["worst"]) EXPECT_EQ(field.second.as<double>(), 0.0) << name << " " << field.first;
  }
}

// An original lookup whose hits came after its answer timeout published the
// safe command for the frame and then the command from those hits (CI saw
// it once, on the first frame). Here the scene holds every answer until the
// next frame comes (at most 25 ms: 10 ms at the glove's 100 Hz), past the
// original lookup's answer timeout (5 ms here, below the glove's period),
// so every frame is answered twice; the lookup under test, given each
// frame's hits at once, answers once, and its answer is the original's last.
TEST(ReplayIntoLookupLate, AnOriginalAnsweredLateIsComparedByItsLastAnswer) {
  const std::string dir = scratch_dir("replay_into_lookup_late");
  const std::string lab = dir + "/glove_late.mcap";
  ASSERT_TRUE(record_from_the_start(dir, lab,
                                    {"hx/glove/right/state", "hx/scene/right/curve_hits", "hx/frames/static", "hx/glove/right/command",
                                     "hx/lookup/right/frames"},
                                    {{"hx_analytic_scene", {"--answer-delay-ms", "25"}},
                                     {"hx_lookup_service", {"--answer-timeout-ms", "5"}}},
                                    {{"hx_dexmo_gateway"}}, 3000))
      << read_file(dir + "/recorder.log");
  YAML::Node report;
  std::string output;
  const int code = replay_into_node({dir, lab, "late", "hx_lookup_service", {"--every-state", "--answer-timeout-ms", "250"},
                                     "lookup_service", "hx/glove/right/command hx/lookup/right/frames", "", ""},
                                    report, output);
  std::printf("%s", output.c_str());
  EXPECT_EQ(code, 0) << output;
  const YAML::Node t = topic_of(report, "hx/glove/right/command");
  ASSERT_TRUE(t);
  EXPECT_GT(t["recorded"].as<uint64_t>(), 60u);  // 3 s at 100 Hz (30 Hz before issue 24)
  EXPECT_GE(t["recorded_repeats"].as<uint64_t>(), t["recorded"].as<uint64_t>() - 2)
      << "every frame of the original was answered late";
  EXPECT_EQ(t["matched"].as<uint64_t>(), t["recorded"].as<uint64_t>());
  EXPECT_EQ(t["unanswered"].as<uint64_t>(), 0u);
  EXPECT_EQ(t["replayed_repeats"].as<uint64_t>(), 0u);
}

TEST_F(ReplayIntoLookup, ExactRefinementMovesTargetsWithinTheirSegmentAndLeavesTheFramesAlone) {
  ASSERT_TRUE(recorded_) << read_file(*dir_ + "/recorder.log");
  // config/glove/lookup.yaml with F re-evaluated inside the hit segment.
  std::string config = read_file(source_dir() + "/config/glove/lookup.yaml");
  const auto at = config.find("refinement: none");
  ASSERT_NE(at, std::string::npos);
  config.replace(at, 16, "refinement: exact");
  const auto model = config.find("../hand/right.yaml");
  ASSERT_NE(model, std::string::npos);
  config.replace(model, 18, source_dir() + "/config/hand/right.yaml");
  const std::string refined = *dir_ + "/lookup_exact.yaml";
  std::ofstream(refined) << config;
  YAML::Node report;
  std::string output;
  const int code = replay_into({"--config", refined}, "refined", report, output);
  std::printf("%s", output.c_str());
  EXPECT_EQ(code, 1) << output;
  const YAML::Node commands = topic_of(report, "hx/glove/right/command");
  EXPECT_GT(commands["mismatched"].as<uint64_t>(), 0u);
  EXPECT_EQ(commands["unanswered"].as<uint64_t>(), 0u);
  // Only the targets move, and by less than one segment of the 128-sample curve.
  for (const auto& field : commands["worst"]) {
    const std::string path = field.first.as<std::string>();
    if (path.find(".target") != std::string::npos) {
      EXPECT_LE(field.second.as<double>(), 1.0 / 127.0) << path;
    } else {
      EXPECT_EQ(field.second.as<double>(), 0.0) << path;
    }
  }
  const YAML::Node frames = topic_of(report, "hx/lookup/right/frames");
  EXPECT_EQ(frames["mismatched"].as<uint64_t>(), 0u);
  EXPECT_EQ(frames["matched"].as<uint64_t>(), frames["recorded"].as<uint64_t>());
}

}  // namespace
}  // namespace hx::test
