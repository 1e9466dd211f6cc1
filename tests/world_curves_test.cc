// The scene service answers the glove's curve queries against hx_world's
// moving objects at their current poses (issue 27, point 1; docs/scene.md
// "Curves against the moving objects"), between real processes, domain 172:
// hx_scene_service on a scene of a table and a box 0.3 m above it
// (movable), this test as the glove's lookup (hx/lookup/right/tables, one
// vertical line per finger through the box's footprint, and
// hx/lookup/right/frames at 100 Hz), and hx_world, started later, dropping
// the box onto the table.
//   - before hx_world runs, every finger hits the table top (z = -0.10 m,
//     the static scene), its material's stiffness;
//   - with hx_world, every hit on the box lies on its top face at a pose
//     hx_world published (the line intersected with that face's plane here,
//     within 1e-9 m): the query read the world's state, not the file's;
//   - the hits fell with the box (from above 0.15 m) and came to rest on its
//     top face at z = 0 on the table, with the box's material's stiffness.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <thread>
#include <vector>

#include "hx/core/clock.h"
#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"
#include "hx/scene/scene_model.h"
#include "hx/world/world_config.h"
#include "hx/world/world_dynamics.h"
#include "support/child_process.h"
#include "support/deep_reader.h"

namespace hx::test {
namespace {

constexpr int kDomain = 172;
constexpr int kFingers = 5;
constexpr double kBoxHalfHeight = 0.05;

double finger_x(int f) { return -0.04 + 0.02 * f; }

/// The z where the vertical line x = `x`, y = 0 meets the top face of the box centred at `c`, turned by `r`.
double top_face_z(const Eigen::Vector3d& c, const Eigen::Quaterniond& r, double x) {
  const Eigen::Vector3d n = r * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d on_face = c + kBoxHalfHeight * n;
  return on_face.z() - (n.x() * (x - on_face.x()) + n.y() * (0.0 - on_face.y())) / n.z();
}
double top_face_z(const hx::WorldObject& o, double x) {
  const hx::Quaternion& q = o.world_from_object().orientation();
  const Eigen::Vector3d c(o.world_from_object().position().x(), o.world_from_object().position().y(),
                          o.world_from_object().position().z());
  return top_face_z(c, Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()), x);
}

/// The box's states of the steps before `first_recorded` (no force acts on
/// it then), from the engine run here from the scene file: the scene
/// service's reader may match hx_world's new writer a few steps before the
/// test's does (a volatile topic), and answer frames from states the test
/// never heard.
std::vector<world::ObjectState> steps_before(const std::string& world_file, uint64_t first_recorded) {
  const world::WorldConfig config = world::load_world_config(world_file);
  world::WorldDynamics engine(scene::load_scene(config.scene_file), config.dynamics);
  std::vector<world::ObjectState> states;
  while (static_cast<uint64_t>(engine.step_count()) + 1 < first_recorded) {
    engine.step();
    states.push_back(engine.state(0));
  }
  return states;
}

class GloveLookup {
 public:
  GloveLookup()
      : participant_(ParticipantOptions{kDomain, "", "hx_loopback", "world_curves_test"}),
        tables_out_(participant_, "hx/lookup/right/tables", "latched", "lookup_service"),
        frames_out_(participant_, "hx/lookup/right/frames", "control_slow", "lookup_service"),
        hits_in_(participant_, "hx/scene/right/curve_hits", recording_qos(participant_, "control_slow"), &wakeup_),
        world_in_(participant_, "hx/world/objects", recording_qos(participant_), &wakeup_) {
    hx::LookupTables tables;
    tables.model_version(7);
    for (int f = 0; f < kFingers; ++f) {
      auto& points = tables.curves()[static_cast<std::size_t>(f)].points();
      for (int i = 0; i < 100; ++i) {  // from z = 0.45 down to -0.2 m, 6.6 mm apart
        hx::Vector3 p;
        p.x(finger_x(f));
        p.z(0.45 - 0.65 * i / 99.0);
        points.push_back(p);
      }
    }
    tables_out_.write(tables);
    frames_.model_version(7);
    for (auto& pose : frames_.world_from_curve()) pose.orientation().w(1.0);  // the curves are in the world
  }
  /// Frames at 100 Hz for `seconds`, recording every hit and world state.
  void run(double seconds) {
    const int64_t end = monotonic_ns() + static_cast<int64_t>(seconds * 1e9);
    while (monotonic_ns() < end) {
      frames_out_.write(frames_);
      const int64_t next = monotonic_ns() + 10'000'000;
      while (monotonic_ns() < next) {
        wakeup_.wait_for(std::chrono::milliseconds(2));
        while (hits_in_.take_next(hits_)) hits.push_back(hits_);
        while (world_in_.take_next(world_))
          if (!world_.objects().empty()) worlds.push_back(world_);
      }
    }
  }
  std::vector<hx::CurveHits> hits;
  std::vector<hx::WorldObjects> worlds;

 private:
  Participant participant_;
  Wakeup wakeup_;
  Writer<hx::LookupTablesPubSubType> tables_out_;
  Writer<hx::CurveFramesPubSubType> frames_out_;
  Reader<hx::CurveHitsPubSubType> hits_in_;
  Reader<hx::WorldObjectsPubSubType> world_in_;
  hx::CurveFrames frames_;
  hx::CurveHits hits_;
  hx::WorldObjects world_;
};

TEST(WorldCurves, TheGlovesCurvesMeetTheMovingBoxWhereTheWorldPublishedIt) {
  const std::string dir = scratch_dir("world_curves");
  std::ofstream(dir + "/drop.yaml")
      << "name: drop\n"
         "materials:\n"
         "  - {name: table, glove_stiffness: 1.5, friction: 0.4}\n"
         "  - {name: foam, glove_stiffness: 0.3, friction: 0.6}\n"
         "objects:\n"
         "  - {name: table_top, box: [1.2, 0.8, 0.04], translation: [0, 0, -0.12], material: table}\n"
         "  - {name: box, box: [0.12, 0.12, 0.10], translation: [0, 0, 0.25], material: foam,\n"
         "     movable: {mass_kg: 0.5}}\n";
  std::ofstream(dir + "/world.yaml") << "scene: drop.yaml\nresume_wait_ms: 0\n";
  GloveLookup lookup;
  ChildProcess scene("hx_scene_service", {"--scene", dir + "/drop.yaml", "--log-level", "warn"}, kDomain,
                     dir + "/scene.log");
  lookup.run(3.0);  // the scene loads; hits on the static scene only
  const std::size_t static_hits = lookup.hits.size();
  ChildProcess world("hx_world", {"--config", dir + "/world.yaml", "--log-level", "warn"}, kDomain,
                     dir + "/world.log");
  lookup.run(2.5);  // the drop (~0.3 s) and the box at rest
  const auto logs = [&] { return read_file(dir + "/scene.log") + read_file(dir + "/world.log"); };
  EXPECT_TRUE(scene.running()) << logs();
  EXPECT_TRUE(world.running()) << logs();
  for (ChildProcess* p : {&world, &scene}) {
    p->signal(SIGTERM);
    EXPECT_EQ(p->wait(std::chrono::seconds(5)), 0);
  }
  ASSERT_GT(static_hits, 20u) << "no curve hits before the world started\n" << logs();
  ASSERT_GT(lookup.worlds.size(), 1000u) << logs();
  ASSERT_GT(lookup.hits.size(), static_hits + 100) << logs();

  // Before the world: the table top, its stiffness.
  std::size_t on_table = 0;
  for (std::size_t i = 0; i < static_hits; ++i)
    for (const hx::CurveHit& h : lookup.hits[i].fingers()) {
      EXPECT_TRUE(h.hit());
      EXPECT_NEAR(h.point().z(), -0.10, 1e-6);  // the table's vertices are floats
      EXPECT_DOUBLE_EQ(h.stiffness(), 1.5);
      ++on_table;
    }

  // With the world: each hit on the box's top face at a published pose (or,
  // before the test heard the world, at the engine's pose of that step).
  const std::vector<world::ObjectState> unheard = steps_before(dir + "/world.yaml", lookup.worlds.front().step());
  std::size_t on_box = 0, unmatched = 0;
  double highest = -1.0, last_z = 0.0;
  for (std::size_t i = static_hits; i < lookup.hits.size(); ++i) {
    for (int f = 0; f < kFingers; ++f) {
      const hx::CurveHit& h = lookup.hits[i].fingers()[static_cast<std::size_t>(f)];
      ASSERT_TRUE(h.hit());
      if (std::abs(h.point().z() + 0.10) < 1e-6) continue;  // the table: before the box's first state
      ++on_box;
      EXPECT_DOUBLE_EQ(h.stiffness(), 0.3);
      EXPECT_NEAR(h.point().x(), finger_x(f), 1e-9);
      double nearest = 1e9;
      for (const hx::WorldObjects& w : lookup.worlds)
        nearest = std::min(nearest, std::abs(top_face_z(w.objects()[0], finger_x(f)) - h.point().z()));
      for (const world::ObjectState& o : unheard)
        nearest = std::min(nearest, std::abs(top_face_z(o.position_m, o.orientation, finger_x(f)) - h.point().z()));
      if (nearest > 1e-9) ++unmatched;
      highest = std::max(highest, h.point().z());
      last_z = h.point().z();
    }
  }
  std::printf("[world curves] %zu hits on the table before hx_world; %zu on the moving box, %zu not on a published "
              "pose; the box's top hit from z %.4f m down to %.4f m; %zu steps before the test heard the world\n",
              on_table, on_box, unmatched, highest, last_z, unheard.size());
  EXPECT_GT(on_box, 500u);
  EXPECT_EQ(unmatched, 0u) << "a hit was not on the box at any pose hx_world published";
  EXPECT_GT(highest, 0.15) << "no hit while the box fell";
  EXPECT_NEAR(last_z, 0.0, 1e-3) << "the box at rest: its top face at z = 0";
}

}  // namespace
}  // namespace hx::test
