// lookup_bench: BM_LookupBuild (5 fingers × 128 samples) and
// BM_InverseMapping (5 fingers, given the hits; with and without refinement).
#include "hx/lookup/inverse_mapping.h"
#include "test_paths.h"

#include <benchmark/benchmark.h>

namespace {

const hx::hand::HandModel& model() {
  static const hx::hand::HandModel m = hx::hand::load_hand_model_file(hx_source_path("config/hand/right.yaml"));
  return m;
}

void BM_LookupBuild(benchmark::State& state) {
  hx::lookup::LookupOptions options;
  options.samples = static_cast<int>(state.range(0));
  for (auto _ : state) {
    hx::lookup::LookupTables tables = hx::lookup::build_lookup_tables(model(), options);
    benchmark::DoNotOptimize(tables.fingers[4].points_curve.back());
  }
}
BENCHMARK(BM_LookupBuild)->Arg(128);

void BM_InverseMapping(benchmark::State& state) {
  static const hx::lookup::LookupTables tables = hx::lookup::build_lookup_tables(model());
  hx::lookup::MaterialTable materials;
  materials.set(0, 1.0);
  hx::lookup::InverseOptions options;
  options.refinement = state.range(0) ? hx::lookup::Refinement::exact : hx::lookup::Refinement::none;
  hx::lookup::CurveFrames frames;
  frames.fill(Eigen::Isometry3d::Identity());
  hx::lookup::CurveHits hits;
  for (int f = 0; f < hx::hand::kFingerCount; ++f) {
    auto& h = hits[static_cast<std::size_t>(f)];
    const auto& c = tables.fingers[static_cast<std::size_t>(f)];
    h.hit = true;
    h.segment = 40 + 5 * f;
    h.fraction = 0.37;
    h.material_id = 0;
    const Eigen::Vector3d a = c.points_curve[static_cast<std::size_t>(h.segment)];
    const Eigen::Vector3d b = c.points_curve[static_cast<std::size_t>(h.segment + 1)];
    h.point_world = a + h.fraction * (b - a);
    h.normal_world = (a - b).normalized();
  }
  hx::lookup::FingerTargets targets;
  for (auto _ : state) {
    hx::lookup::commands_from_hits(model(), tables, materials, options, frames, hits, targets);
    benchmark::DoNotOptimize(targets);
  }
  state.SetLabel(state.range(0) ? "refinement=exact" : "refinement=none");
}
BENCHMARK(BM_InverseMapping)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
