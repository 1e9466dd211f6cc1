// The dynamics step of hx_world with 1, 10 and 100 movable boxes on the
// small scene's table (config/scenes/small.yaml: table, book, duck and Wuson
// meshes as static colliders), one box pushed by a hand force each step.
// The boxes drop from 0.25 m onto a 10 x 10 grid (8 cm apart) and settle for
// 1 s before the steps are timed; p50/p99 per step are counters.
//   build/bin/world_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <vector>

#include "hx/scene/scene_model.h"
#include "hx/world/world_dynamics.h"

namespace {

std::string source_dir() {
  const char* root = std::getenv("HX_SOURCE_DIR");
  return root != nullptr ? root : "/work/main";
}

hx::scene::SceneModel scene_with_boxes(int count) {
  hx::scene::SceneModel model = hx::scene::load_scene(source_dir() + "/config/scenes/small.yaml");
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
  return model;
}

void BM_WorldStep(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  hx::world::WorldDynamics world(scene_with_boxes(count), {});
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
BENCHMARK(BM_WorldStep)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
