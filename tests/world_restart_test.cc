// hx_world killed and restarted resumes from the last state it published,
// not from the scene file's (issue 27, "Faults"): a box dropped from 0.3 m
// above the table comes to rest; after kill -9 the new hx_world, hearing
// hx/world/last_state (latched, every 10 steps), starts with the box resting
// on the table and counts its steps on from where the last state left them.
// Transient local is the writer's: with the writer killed nobody holds it,
// so the restart reads the world's resume file (hx/world/resume_file.h).
// Domain 170.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "hx/core/clock.h"
#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"
#include "support/child_process.h"
#include "support/deep_reader.h"

namespace hx::test {
namespace {

constexpr int kDomain = 170;

Eigen::Vector3d position(const hx::WorldObjects& w) {
  const hx::Vector3& p = w.objects().at(0).world_from_object().position();
  return {p.x(), p.y(), p.z()};
}

class WorldReader {
 public:
  WorldReader()
      : participant_(ParticipantOptions{kDomain, "", "hx_loopback", "world_restart_test"}),
        in_(participant_, std::string(topics::kWorldObjects.name), recording_qos(participant_), &wakeup_) {}
  /// Reads until `done(samples)` or `timeout_s`; true when done.
  template <class Done>
  bool read_until(double timeout_s, Done done) {
    const int64_t until = monotonic_ns() + static_cast<int64_t>(timeout_s * 1e9);
    while (monotonic_ns() < until) {
      wakeup_.wait_for(std::chrono::milliseconds(5));
      while (in_.take_next(sample_))
        if (!sample_.objects().empty()) samples.push_back(sample_);
      if (done(samples)) return true;
    }
    return false;
  }
  std::vector<hx::WorldObjects> samples;

 private:
  Participant participant_;
  Wakeup wakeup_;
  Reader<hx::WorldObjectsPubSubType> in_;
  hx::WorldObjects sample_;
};

TEST(WorldRestart, AKilledWorldResumesFromItsLastPublishedState) {
  const std::string dir = scratch_dir("world_restart");
  std::ofstream(dir + "/drop.yaml") << "name: drop\n"
                                       "materials:\n"
                                       "  - {name: wood, glove_stiffness: 1.2, friction: 0.4}\n"
                                       "objects:\n"
                                       "  - {name: table_top, box: [1.2, 0.8, 0.04], translation: [0, 0, -0.12], material: wood}\n"
                                       "  - {name: box, box: [0.12, 0.12, 0.10], translation: [0, 0, 0.25], material: wood,\n"
                                       "     movable: {mass_kg: 0.5}}\n";
  std::filesystem::remove(dir + "/resume.txt");
  std::ofstream(dir + "/world.yaml") << "scene: drop.yaml\nresume_wait_ms: 500\nresume_file: resume.txt\n";
  const std::vector<std::string> args = {"--config", dir + "/world.yaml", "--log-level", "info"};

  WorldReader reader;
  auto first = std::make_unique<ChildProcess>("hx_world", args, kDomain, dir + "/world_1.log");
  // At rest on the table (top face z = -0.10: the box centre at -0.05).
  const auto resting = [](const std::vector<hx::WorldObjects>& s) {
    if (s.empty()) return false;
    const hx::Vector3& v = s.back().objects()[0].linear_velocity();
    return std::abs(position(s.back()).z() + 0.05) < 1e-3 && std::hypot(v.x(), v.y(), v.z()) < 1e-3 &&
           s.back().step() > 800;
  };
  ASSERT_TRUE(reader.read_until(10.0, resting)) << read_file(dir + "/world_1.log");
  EXPECT_NEAR(position(reader.samples.front()).z(), 0.25, 0.02);  // it started from the file
  first->signal(SIGKILL);
  first->wait(std::chrono::seconds(5));
  reader.read_until(0.2, [](const auto&) { return false; });  // what was in flight
  const hx::WorldObjects last = reader.samples.back();
  const std::size_t before = reader.samples.size();

  ChildProcess second("hx_world", args, kDomain, dir + "/world_2.log");
  ASSERT_TRUE(reader.read_until(10.0, [&](const auto& s) { return s.size() > before + 200; }))
      << read_file(dir + "/world_2.log");
  const hx::WorldObjects& resumed = reader.samples[before];
  std::printf("[world restart] killed at step %llu (box z %.4f m); the restarted world's first step %llu, box z %.4f m\n",
              static_cast<unsigned long long>(last.step()), position(last).z(),
              static_cast<unsigned long long>(resumed.step()), position(resumed).z());
  // The file is written every 10 ms from the state of every 10th step: at
  // most ~20 steps older than the last one published.
  EXPECT_GT(resumed.step() + 25, last.step());
  EXPECT_LE(resumed.step(), last.step() + 1);
  EXPECT_NEAR(position(resumed).z(), -0.05, 1e-3);  // on the table, not 0.25 m above it
  EXPECT_LT((position(resumed) - position(last)).norm(), 1e-3);
  EXPECT_NEAR(position(reader.samples.back()).z(), -0.05, 1e-3);  // and stays there
  EXPECT_NE(read_file(dir + "/world_2.log").find("resumed from step"), std::string::npos)
      << read_file(dir + "/world_2.log");
  second.signal(SIGTERM);
  EXPECT_EQ(second.wait(std::chrono::seconds(5)), 0);
}

}  // namespace
}  // namespace hx::test
