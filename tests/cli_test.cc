// The hx command against a real demo graph (hx_probe publish → filter):
// topics lists the demo's topics with their measured rates, status lists the
// nodes, echo decodes samples, and every tool fails clearly when nothing
// answers or the input is bad.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <thread>

#include "support/child_process.h"

namespace hx::test {
namespace {

class CliWithDemo : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(scratch_dir("cli_demo"));
    source_ = new ChildProcess("hx_probe", {"publish", "--topic", "hx/demo/signal", "--rate", "1000", "--log-level", "warn"},
                               kDomain, *dir_ + "/source.log");
    filter_ = new ChildProcess("hx_probe", {"filter", "--in", "hx/demo/signal", "--out", "hx/demo/filtered", "--rate", "30",
                                            "--log-level", "warn"},
                               kDomain, *dir_ + "/filter.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  }
  static void TearDownTestSuite() {
    delete filter_;
    delete source_;
    delete dir_;
  }
  static constexpr int kDomain = 54;
  static std::string* dir_;
  static ChildProcess* source_;
  static ChildProcess* filter_;
};
std::string* CliWithDemo::dir_ = nullptr;
ChildProcess* CliWithDemo::source_ = nullptr;
ChildProcess* CliWithDemo::filter_ = nullptr;

// hx topics (reception counts) and hx status (the nodes' own loop counts)
// over the same seconds: each tool's rate is checked against the other's.
// Neither is compared with the nominal 1 kHz, which this machine keeps only
// as well as its scheduler lets it (bench/loop_latency.sh measures that).
struct TopicsAndStatus {
  std::map<std::string, YAML::Node> topics, status;
  std::string topics_out, status_out;
  int topics_code = -1, status_code = -1;
};
TopicsAndStatus topics_and_status(int domain) {
  TopicsAndStatus r;
  std::thread status([&] { r.status_out = run_capture(hx_command(domain, "status --json --timeout 3"), &r.status_code); });
  r.topics_out = run_capture(hx_command(domain, "topics --json --duration 3"), &r.topics_code);
  status.join();
  if (r.topics_code == 0) {
    const YAML::Node all = YAML::Load(r.topics_out);
    for (std::size_t i = 0; i < all.size(); ++i) r.topics[all[i]["topic"].as<std::string>()] = all[i];
  }
  if (r.status_code == 0) {
    const YAML::Node all = YAML::Load(r.status_out);
    for (std::size_t i = 0; i < all.size(); ++i) r.status[all[i]["component"].as<std::string>()] = all[i];
  }
  return r;
}

TEST_F(CliWithDemo, TopicsListsTheDemoTopicsWithTypesCountsAndRates) {
  const TopicsAndStatus both = topics_and_status(kDomain);
  ASSERT_EQ(both.topics_code, 0) << both.topics_out;
  ASSERT_EQ(both.status_code, 0) << both.status_out;
  ASSERT_TRUE(both.status.count("probe_publish")) << both.status_out;
  ASSERT_TRUE(both.status.count("probe_filter")) << both.status_out;
  const double published = both.status.at("probe_publish")["rate_hz"].as<double>();
  const double filtered = both.status.at("probe_filter")["rate_hz"].as<double>();
  const std::string& out = both.topics_out;
  auto by_name = both.topics;
  int code = -1;
  ASSERT_TRUE(by_name.count("hx/demo/signal")) << out;
  ASSERT_TRUE(by_name.count("hx/demo/filtered")) << out;
  ASSERT_TRUE(by_name.count("hx/diagnostics/status")) << out;
  EXPECT_EQ(by_name["hx/demo/signal"]["type"].as<std::string>(), "hx::Signal");
  EXPECT_EQ(by_name["hx/demo/signal"]["writers"].as<int>(), 1);
  EXPECT_EQ(by_name["hx/demo/signal"]["readers"].as<int>(), 1);  // the filter
  std::printf("hx/demo/signal: %.1f Hz received, %.1f Hz by the publisher's loop\n",
              by_name["hx/demo/signal"]["rate_hz"].as<double>(), published);
  EXPECT_NEAR(by_name["hx/demo/signal"]["rate_hz"].as<double>(), published, 0.1 * published);
  EXPECT_NEAR(by_name["hx/demo/filtered"]["rate_hz"].as<double>(), filtered, 0.1 * filtered);
  EXPECT_NEAR(by_name["hx/demo/filtered"]["rate_hz"].as<double>(), 30.0, 3.0);
  EXPECT_EQ(by_name["hx/diagnostics/status"]["writers"].as<int>(), 2);
  // The table form names the same topics.
  const std::string table = run_capture(hx_command(kDomain, "topics --duration 2"), &code);
  EXPECT_EQ(code, 0);
  EXPECT_NE(table.find("hx/demo/filtered"), std::string::npos) << table;
  EXPECT_NE(table.find("RATE (Hz)"), std::string::npos) << table;
}

TEST_F(CliWithDemo, StatusListsTheDemoNodesWithRateAndJitter) {
  const TopicsAndStatus both = topics_and_status(kDomain);
  ASSERT_EQ(both.status_code, 0) << both.status_out;
  ASSERT_EQ(both.topics_code, 0) << both.topics_out;
  const std::string& out = both.status_out;
  auto by_name = both.status;
  int code = -1;
  ASSERT_TRUE(by_name.count("probe_publish")) << out;
  ASSERT_TRUE(by_name.count("probe_filter")) << out;
  ASSERT_TRUE(both.topics.count("hx/demo/signal")) << both.topics_out;
  const double received = both.topics.at("hx/demo/signal")["rate_hz"].as<double>();
  EXPECT_EQ(by_name["probe_publish"]["state"].as<std::string>(), "running");
  EXPECT_EQ(by_name["probe_publish"]["target_rate_hz"].as<double>(), 1000.0);
  EXPECT_NEAR(by_name["probe_publish"]["rate_hz"].as<double>(), received, 0.1 * received);
  EXPECT_LE(by_name["probe_publish"]["rate_hz"].as<double>(), 1010.0);
  EXPECT_NEAR(by_name["probe_filter"]["rate_hz"].as<double>(), 30.0, 3.0);
  EXPECT_GT(by_name["probe_publish"]["jitter_p99_us"].as<double>(), 0.0);
  const std::string table = run_capture(hx_command(kDomain, "status --timeout 2"), &code);
  EXPECT_EQ(code, 0);
  EXPECT_NE(table.find("JITTER p99"), std::string::npos) << table;
  EXPECT_NE(table.find("probe_filter"), std::string::npos) << table;
}

TEST_F(CliWithDemo, EchoPrintsDecodedSamplesAsJsonLinesAndYaml) {
  int code = -1;
  const std::string out = run_capture(hx_command(kDomain, "echo hx/demo/filtered -n 3 --json"), &code);
  ASSERT_EQ(code, 0) << out;
  std::istringstream lines(out);
  std::string line;
  int n = 0;
  uint64_t last_seq = 0;
  while (std::getline(lines, line)) {
    const YAML::Node s = YAML::Load(line);
    EXPECT_EQ(s["header"]["source"].as<std::string>(), "probe_filter");
    EXPECT_GT(s["header"]["seq"].as<uint64_t>(), last_seq);
    last_seq = s["header"]["seq"].as<uint64_t>();
    EXPECT_LE(std::abs(s["value"].as<double>()), 1.0);
    ++n;
  }
  EXPECT_EQ(n, 3);
  const std::string yaml = run_capture(hx_command(kDomain, "echo hx/diagnostics/status -n 1"), &code);
  ASSERT_EQ(code, 0);
  EXPECT_EQ(yaml.rfind("---\n", 0), 0u) << yaml;
  EXPECT_NE(yaml.find("jitter_p99_us:"), std::string::npos) << yaml;
}

TEST(Cli, NothingAnsweringGivesAClearMessageAndNonZeroExit) {
  int code = 0;
  std::string out = run_capture(hx_command(55, "topics --duration 1 2>&1"), &code);
  EXPECT_EQ(code, 1);
  EXPECT_NE(out.find("no topics found on domain 55"), std::string::npos) << out;
  out = run_capture(hx_command(55, "status --timeout 1 2>&1"), &code);
  EXPECT_EQ(code, 1);
  EXPECT_NE(out.find("no ComponentStatus on domain 55"), std::string::npos) << out;
  out = run_capture(hx_command(55, "echo hx/nothing --timeout 1 2>&1"), &code);
  EXPECT_EQ(code, 1);
  EXPECT_NE(out.find("no writer on 'hx/nothing'"), std::string::npos) << out;
}

TEST(Cli, HelpListsTheSubcommands) {
  int code = -1;
  const std::string out = run_capture(binary_dir() + "/hx --help", &code);
  EXPECT_EQ(code, 0);
  for (const char* sub : {"topics", "echo", "status", "launch", "record", "info", "replay"}) EXPECT_NE(out.find(sub), std::string::npos) << sub;
}

TEST(Cli, LaunchNamesTheFileAndLineOfABadDeployment) {
  const std::string dir = scratch_dir("cli_launch_bad");
  std::ofstream(dir + "/bad.yaml") << "name: bad\nnodes:\n  - name: a\n    command: hx_probe\n    start_delay_s: soon\n";
  int code = 0;
  const std::string out = run_capture(hx_command(56, "launch " + dir + "/bad.yaml 2>&1"), &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(out.find("bad.yaml:5: nodes[0].start_delay_s: expected a number, got 'soon'"), std::string::npos) << out;
}

TEST(Cli, LaunchRunsADeploymentAndStopsItAfterDuration) {
  const std::string dir = scratch_dir("cli_launch_demo");
  int code = -1;
  const std::string out = run_capture(
      hx_command(57, "launch " + source_dir() + "/config/deploy/demo.yaml --duration 4 --status-every 2.5 2>&1"), &code);
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("probe_filter"), std::string::npos) << out;  // from the status table
  EXPECT_NE(out.find("stopped"), std::string::npos) << out;
}

}  // namespace
}  // namespace hx::test
