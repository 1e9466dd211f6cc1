// Devices are instances (issue 23, docs/architecture.md "Devices are
// instances"), between real processes over real DDS:
//  - two gloves of two names (right and left), each with its own lookup and
//    scene stand-in, on one domain: each gateway takes only its own lookup's
//    commands, nothing is dropped as a second writer;
//  - a second glove gateway started under the name of the first (a user's
//    slip): the lookup follows the first glove and names the second in its
//    status (last_error, second_writer_samples); the second takes none of
//    the commands the lookup computed for the first (counted as
//    commands_for_another_device), however their states' seqs coincide.
// DDS domains 125 and 126.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hx/core/clock.h"
#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"
#include "hx/diagnosticsPubSubTypes.h"
#include "support/child_process.h"

namespace hx::test {
namespace {

/// The newest ComponentStatus of every node on a domain.
class StatusBoard {
 public:
  explicit StatusBoard(int domain)
      : participant_(ParticipantOptions{domain, "", "hx_loopback", "instances_test"}),
        in_(participant_, std::string(topics::kStatus.name), std::string(topics::kStatus.qos_profile)) {}
  /// Reads statuses for `seconds`.
  void watch_for(double seconds) {
    const int64_t end = monotonic_ns() + static_cast<int64_t>(seconds * 1e9);
    while (monotonic_ns() < end) {
      while (in_.take_next(status_)) latest_[status_.name().to_string()] = status_;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  /// A value of `node`'s newest status (NaN when absent).
  double value(const std::string& node, const std::string& name) const {
    const auto it = latest_.find(node);
    if (it == latest_.end()) return std::nan("");
    for (const hx::NamedValue& v : it->second.values())
      if (v.name().to_string() == name) return v.value();
    return std::nan("");
  }
  std::string last_error(const std::string& node) const {
    const auto it = latest_.find(node);
    return it == latest_.end() ? "(no status)" : it->second.last_error().to_string();
  }
  bool has(const std::string& node) const { return latest_.count(node) > 0; }

 private:
  Participant participant_;
  Reader<hx::ComponentStatusPubSubType> in_;
  hx::ComponentStatus status_;
  std::map<std::string, hx::ComponentStatus> latest_;
};

/// One glove's loop: the analytic scene stand-in and the lookup for it.
struct GloveServices {
  GloveServices(const std::string& dir, int domain, const std::string& glove)
      : scene("hx_analytic_scene", {"--glove", glove, "--log-level", "warn"}, domain, dir + "/scene_" + glove + ".log"),
        lookup("hx_lookup_service", {"--glove", glove, "--log-level", "warn"}, domain,
               dir + "/lookup_" + glove + ".log") {}
  ChildProcess scene;
  ChildProcess lookup;
};

std::unique_ptr<ChildProcess> glove_gateway(const std::string& dir, int domain, const std::vector<std::string>& args,
                                            const std::string& log) {
  std::vector<std::string> all = args;
  all.insert(all.end(), {"--log-level", "warn"});
  return std::make_unique<ChildProcess>("hx_dexmo_gateway", all, domain, dir + "/" + log);
}

TEST(Instances, TwoGlovesOfTwoNamesEachTakeOnlyTheirOwnLookupsCommands) {
  const std::string dir = scratch_dir("instances_two_gloves");
  constexpr int kDomain = 125;
  GloveServices right(dir, kDomain, "right");
  GloveServices left(dir, kDomain, "left");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // discovery before the hands move
  auto right_gateway = glove_gateway(dir, kDomain, {"--glove", "right"}, "gateway_right.log");
  auto left_gateway = glove_gateway(dir, kDomain, {"--glove", "left"}, "gateway_left.log");
  StatusBoard board(kDomain);
  board.watch_for(6.0);
  // Named after their devices: no --name given.
  for (const char* node : {"dexmo_gateway", "dexmo_gateway_left", "lookup_service", "lookup_service_left"})
    ASSERT_TRUE(board.has(node)) << node << " has no status; " << read_file(dir + "/gateway_left.log");
  for (const char* gateway : {"dexmo_gateway", "dexmo_gateway_left"}) {
    EXPECT_GT(board.value(gateway, "commands_accepted"), 50.0) << gateway;
    EXPECT_EQ(board.value(gateway, "commands_for_another_device"), 0.0) << gateway;
    EXPECT_EQ(board.value(gateway, "second_writer_samples"), 0.0) << gateway;
  }
  for (const char* lookup : {"lookup_service", "lookup_service_left"}) {
    EXPECT_EQ(board.value(lookup, "second_writer_samples"), 0.0) << lookup;
    EXPECT_EQ(board.last_error(lookup), "") << lookup;
  }
}

TEST(Instances, ASecondGloveUnderTheFirstsNameIsNamedAndTakesNoneOfItsCommands) {
  const std::string dir = scratch_dir("instances_same_name");
  constexpr int kDomain = 126;
  GloveServices services(dir, kDomain, "right");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  auto first = glove_gateway(dir, kDomain, {"--name", "first_glove"}, "first.log");
  StatusBoard board(kDomain);
  board.watch_for(2.0);
  ASSERT_GT(board.value("first_glove", "commands_accepted"), 10.0) << read_file(dir + "/first.log");
  // The slip: another gateway of the glove "right" (the default).
  auto second = glove_gateway(dir, kDomain, {"--name", "second_glove"}, "second.log");
  board.watch_for(5.0);
  ASSERT_TRUE(board.has("second_glove")) << read_file(dir + "/second.log");
  // The lookup follows the first glove and names the second.
  EXPECT_GT(board.value("lookup_service", "second_writer_samples"), 50.0);
  const std::string error = board.last_error("lookup_service");
  EXPECT_NE(error.find("hx/glove/right/state has a second writer, 'second_glove', beside 'first_glove'"),
            std::string::npos)
      << error;
  // The second gateway sees every command, and takes none: they answer the first's states.
  EXPECT_GT(board.value("second_glove", "commands_for_another_device"), 50.0) << read_file(dir + "/second.log");
  EXPECT_EQ(board.value("second_glove", "commands_accepted"), 0.0);
  EXPECT_EQ(board.value("first_glove", "commands_for_another_device"), 0.0);
  EXPECT_GT(board.value("first_glove", "commands_accepted"), 100.0);
}

}  // namespace
}  // namespace hx::test
