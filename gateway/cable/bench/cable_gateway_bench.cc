// Cost of the cable gateway's per-cycle work: the sim driver's 1 ms cycle
// (10 physics substeps + 1 inner-loop step), the inner loop alone and the
// safety guard. Run: cable_gateway_bench (Google Benchmark flags apply).
#include <benchmark/benchmark.h>

#include <cstdlib>

#include "hx/cable_gateway/cable_gateway.h"
#include "hx/cable_gateway/sim_driver.h"

namespace hx::cable_gateway {
namespace {

Platform bench_platform() {
  Platform p;
  p.geometry = tension::make_geometry(0.5, 0.5, 0.5, 1.0, 30.0, 0.040, 0.085);
  return p;
}

void BM_SimDriverCycle(benchmark::State& state) {
  tension::EffectorPose centre;
  centre.grasp_radius_m = 0.085;
  SimCableDriver driver(bench_platform(), std::make_unique<SinusoidHandTrajectory>(centre, Eigen::Vector3d(0.05, 0.02, 0.02), 2.0));
  if (!driver.configure(SimParams{}).ok) state.SkipWithError("configure failed");
  CableSetpoint set;
  set.tensions_n.fill(1.0);
  CableReading reading;
  for (auto _ : state) {
    driver.write(0, set);
    driver.read(0, reading);
    benchmark::DoNotOptimize(reading);
  }
  state.SetLabel("one 1 ms gateway cycle of simulated time");
}
BENCHMARK(BM_SimDriverCycle);

void BM_InnerLoopUpdate(benchmark::State& state) {
  InnerLoop loop{InnerLoopParams{}};
  StringArray lengths, tensions;
  lengths.fill(0.8);
  tensions.fill(1.0);
  loop.reset(lengths);
  CableSetpoint set;
  set.tensions_n.fill(2.0);
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-5;
    lengths[0] = 0.8 + t;
    benchmark::DoNotOptimize(loop.update(tensions, lengths, set));
  }
}
BENCHMARK(BM_InnerLoopUpdate);

void BM_CommandGuardUpdate(benchmark::State& state) {
  CommandGuard guard{SafetyParams{}};
  StringArray start;
  start.fill(1.0);
  guard.reset(start, 0);
  CableSetpoint command;
  command.tensions_n.fill(10.0);
  std::int64_t now = 0;
  for (auto _ : state) {
    now += 1'000'000;
    guard.submit(command, now);
    benchmark::DoNotOptimize(guard.update(now));
  }
}
BENCHMARK(BM_CommandGuardUpdate);

}  // namespace
}  // namespace hx::cable_gateway

BENCHMARK_MAIN();
