// hx_world killed and restarted resumes from the last state it published,
// not from the scene file's (issue 27, "Faults"): a box dropped from 0.3 m
// above the table comes to rest; after kill -9 the new hx_world, hearing
// hx/world/last_state (latched, every 10 steps), starts with the box resting
// on the table and counts its steps on from where the last state left them.
// Transient local is the writer's: with the writer killed nobody holds it,
// so the restart reads the world's resume file (hx/world/resume_file.h).
// Throughout, the live view (hx_view, hx/view/live at 30 Hz) draws the box
// where hx_world published it: every cube drawn is at a published pose, it
// falls with the box, greys while the world is killed and is drawn live at
// the resumed pose after the restart; hx echo shows the objects' states.
// Domain 170.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "hx/core/clock.h"
#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"
#include "hx/foxglovePubSubTypes.h"
#include "support/child_process.h"
#include "support/deep_reader.h"

namespace hx::test {
namespace {

constexpr int kDomain = 170;

Eigen::Vector3d position(const hx::WorldObjects& w) {
  const hx::Vector3& p = w.objects().at(0).world_from_object().position();
  return {p.x(), p.y(), p.z()};
}

/// The box as hx_view's "world/objects" entity drew it.
struct Drawn {
  Eigen::Vector3d position;
  bool live = false;
};

/// hx/world/objects, every sample, and hx_view's hx/view/live box.
class WorldReader {
 public:
  WorldReader()
      : participant_(ParticipantOptions{kDomain, "", "hx_loopback", "world_restart_test"}),
        in_(participant_, std::string(topics::kWorldObjects.name), recording_qos(participant_), &wakeup_),
        view_in_(participant_, std::string(topics::kViewLive.name), recording_qos(participant_, "control_slow", 1024),
                 &wakeup_) {}
  /// Reads until `done(samples)` or `timeout_s`; true when done.
  template <class Done>
  bool read_until(double timeout_s, Done done) {
    const int64_t until = monotonic_ns() + static_cast<int64_t>(timeout_s * 1e9);
    while (monotonic_ns() < until) {
      wakeup_.wait_for(std::chrono::milliseconds(5));
      while (in_.take_next(sample_))
        if (!sample_.objects().empty()) samples.push_back(sample_);
      while (view_in_.take_next(view_))
        for (const foxglove::SceneEntity& e : view_.entities()) {
          if (e.id() != "world/objects" || e.cubes().empty()) continue;
          const auto& p = e.cubes()[0].pose().position();
          drawn.push_back({{p.x(), p.y(), p.z()}, !e.metadata().empty() && e.metadata()[0].value() == "true"});
        }
      if (done(samples)) return true;
    }
    return false;
  }
  std::vector<hx::WorldObjects> samples;
  std::vector<Drawn> drawn;

 private:
  Participant participant_;
  Wakeup wakeup_;
  Reader<hx::WorldObjectsPubSubType> in_;
  Reader<foxglove::SceneUpdatePubSubType> view_in_;
  hx::WorldObjects sample_;
  foxglove::SceneUpdate view_;
};

/// Whether `p` is a box position some sample of `samples` published.
bool published(const std::vector<hx::WorldObjects>& samples, const Eigen::Vector3d& p) {
  return std::any_of(samples.begin(), samples.end(), [&](const hx::WorldObjects& w) { return position(w) == p; });
}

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
  ChildProcess view("hx_view", {"--scene", dir + "/drop.yaml", "--log-level", "warn"}, kDomain, dir + "/view.log");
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
  const std::size_t drawn_alive = reader.drawn.size();
  reader.read_until(1.0, [](const auto&) { return false; });  // the world silent: the view greys the box
  const std::size_t drawn_before = reader.drawn.size();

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

  // hx echo shows the objects' states.
  int code = -1;
  const std::string echo = run_capture(hx_command(kDomain, "echo hx/world/objects -n 1 --timeout 5 2>&1"), &code);
  EXPECT_EQ(code, 0) << echo;
  for (const char* field : {"name: \"box\"", "world_from_object", "linear_velocity", "applied_force_n"})
    EXPECT_NE(echo.find(field), std::string::npos) << field << " in\n" << echo;

  // The live view: the box drawn where the world published it, falling, greyed while the world was silent.
  reader.read_until(0.5, [](const auto&) { return false; });
  second.signal(SIGTERM);
  EXPECT_EQ(second.wait(std::chrono::seconds(5)), 0);
  EXPECT_TRUE(view.running()) << read_file(dir + "/view.log");
  view.signal(SIGTERM);
  EXPECT_EQ(view.wait(std::chrono::seconds(5)), 0);
  ASSERT_GT(drawn_alive, 10u) << read_file(dir + "/view.log");
  std::size_t unpublished = 0, falling = 0;
  for (std::size_t i = 0; i < reader.drawn.size(); ++i) {
    if (!published(reader.samples, reader.drawn[i].position)) ++unpublished;
    if (i < drawn_alive && reader.drawn[i].position.z() > 0.0) ++falling;
  }
  std::size_t silent_grey = 0, silent_live = 0;
  for (std::size_t i = drawn_alive; i < drawn_before; ++i) (reader.drawn[i].live ? silent_live : silent_grey)++;
  std::printf("[world view] %zu boxes drawn (%zu while it fell, above z = 0), %zu not at a published pose; "
              "while the world was killed %zu drawn grey, %zu live; last drawn z %.4f m, %s\n",
              reader.drawn.size(), falling, unpublished, silent_grey, silent_live, reader.drawn.back().position.z(),
              reader.drawn.back().live ? "live" : "grey");
  EXPECT_EQ(unpublished, 0u);
  EXPECT_GT(falling, 3u);  // a 0.3 m drop takes ~250 ms: several 30 Hz frames
  EXPECT_GT(silent_grey, 10u);
  EXPECT_LE(silent_live, 10u);  // the view greys after 250 ms of silence
  EXPECT_TRUE(reader.drawn.back().live);
  EXPECT_NEAR(reader.drawn.back().position.z(), -0.05, 1e-3);
}

}  // namespace
}  // namespace hx::test
