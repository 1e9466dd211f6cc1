// The dynamics step of hx_world with 1, 10 and 100 movable boxes, one box
// pushed by a hand force each step, on two scenes:
//
//   BM_WorldStep/N              the small scene's table (config/scenes/small.yaml:
//                               table, book, duck and Wuson meshes as static colliders)
//   BM_WorldStep/paper_scale/N  the paper-scale scene (config/scenes/paper_scale.yaml,
//                               the scene service's BM_CurveQuery scene), its static
//                               colliders built as the node builds them: only those
//                               meeting config/world/world.yaml's static_region_m
//   BM_WorldBuild/paper_scale   building those static colliders (Bullet BVH trees),
//                               no boxes: what a start of hx_world on that scene pays
//
// The boxes drop from 0.25 m onto a 10 x 10 grid (8 cm apart) and settle for
// 1 s before the steps are timed; p50/p99 per step are counters.
//   build/bin/world_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include "hx/scene/scene_model.h"
#include "hx/world/world_config.h"
#include "hx/world/world_dynamics.h"

namespace {

std::string source_dir() {
  const char* root = std::getenv("HX_SOURCE_DIR");
  return root != nullptr ? root : "/work/main";
}

void add_boxes(hx::scene::SceneModel& model, int count) {
  for (int i = 0; i < count; ++i) {
    hx::scene::MovableObject box;
    box.name = "box_" + std::to_string(i);
    box.box_size_m = Eigen::Vector3d::Constant(0.05);
    box.world_from_object.translation() = Eigen::Vector3d(-0.36 + 0.08 * (i % 10), -0.36 + 0.08 * (i / 10), 0.25);
    box.mass_kg = 0.2;
    box.inertia_kg_m2 = Eigen::Vector3d::Constant(0.2 * 2 * 0.0025 / 12.0);
    box.friction = 0.5;
    model.movable_objects.push_back(box);
  }
}

// The node's own path: hx_world's file with the paper-scale scene as its
// --scene, so the step, gravity and static_region_m are the node's.
const hx::world::WorldConfig& paper_world_config() {
  static const hx::world::WorldConfig config = hx::world::load_world_config(
      source_dir() + "/config/world/world.yaml", source_dir() + "/config/scenes/paper_scale.yaml");
  return config;
}

// Loaded once (assimp import, ~0.5 s): the smoke run pays for it once.
const hx::scene::SceneModel& paper_scene() {
  static const hx::scene::SceneModel model = hx::scene::load_scene(paper_world_config().scene_file);
  return model;
}

// Steps `world` (settled for 1 s first) with one box pushed each step; p50/p99 counters.
void time_steps(benchmark::State& state, hx::world::WorldDynamics& world) {
  for (int k = 0; k < 1000; ++k) world.step();
  std::vector<double> step_us;
  step_us.reserve(1 << 20);
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    world.apply_force(0, Eigen::Vector3d(0.5, 0.0, 0.0), world.state(0).position_m);
    world.step();
    step_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(step_us.begin(), step_us.end());
  const auto at = [&](double q) { return step_us[static_cast<std::size_t>(q * static_cast<double>(step_us.size() - 1))]; };
  state.counters["p50_us"] = at(0.5);
  state.counters["p99_us"] = at(0.99);
  state.counters["static_colliders"] = static_cast<double>(world.static_collider_count());
}

// The small scene, with all its colliders (no static_region_m), as before.
void BM_WorldStep(benchmark::State& state) {
  hx::scene::SceneModel model = hx::scene::load_scene(source_dir() + "/config/scenes/small.yaml");
  add_boxes(model, static_cast<int>(state.range(0)));
  hx::world::WorldDynamics world(model, {});
  time_steps(state, world);
}
BENCHMARK(BM_WorldStep)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);

void BM_WorldStepPaperScale(benchmark::State& state) {
  hx::scene::SceneModel model = paper_scene();
  add_boxes(model, static_cast<int>(state.range(0)));
  hx::world::WorldDynamics world(model, paper_world_config().dynamics);
  time_steps(state, world);
}
BENCHMARK(BM_WorldStepPaperScale)
    ->Name("BM_WorldStep/paper_scale")
    ->Arg(1)
    ->Arg(10)
    ->Arg(100)
    ->Unit(benchmark::kMicrosecond);

void BM_WorldBuild(benchmark::State& state) {
  const hx::scene::SceneModel& model = paper_scene();
  const hx::world::WorldOptions& options = paper_world_config().dynamics;
  std::size_t static_colliders = 0;
  for (auto _ : state) {
    hx::world::WorldDynamics world(model, options);
    static_colliders = world.static_collider_count();
    benchmark::DoNotOptimize(static_colliders);
  }
  std::size_t triangles = 0;
  for (const hx::scene::Collider& c : model.colliders)
    if (options.static_region_m.intersects(c.world_bounds)) triangles += c.triangles.size();
  state.counters["static_colliders"] = static_cast<double>(static_colliders);
  state.counters["static_triangles"] = static_cast<double>(triangles);
  state.counters["scene_colliders"] = static_cast<double>(model.colliders.size());
}
BENCHMARK(BM_WorldBuild)->Name("BM_WorldBuild/paper_scale")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
