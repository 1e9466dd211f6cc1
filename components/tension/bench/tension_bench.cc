// Benchmarks of hx_tension. Run:
//   tension_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// BM_TensionDistribution/{optimal,glpk,pseudoinverse}: the 6x8 problem (2-D
// null space) on the same 1024 random (pose, feasible wrench) inputs, cycled.
// BM_TensionDistribution/optimal_warm: the optimal solver on a smooth closed
// trajectory of poses and wrenches (1024 steps), where the previous cycle's
// active LP rows are a good warm start; not comparable input to /optimal.
// BM_TensionDistributionGrasp/...: the same for the 7x8 matrix with the grasp row.
// BM_CableForwardKinematics: warm-started solve along a closed 1 kHz
// trajectory (about 1 mm and 0.2 deg per step).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "glpk_reference.h"
#include "hx/tension/forward_kinematics.h"
#include "hx/tension/tension_distribution.h"
#include "test_support.h"

namespace hx::tension {
namespace {

constexpr int kCases = 1024;

template <int R>
struct Cases {
  Geometry geometry;
  std::vector<Eigen::Matrix<double, R, kStringCount>> structure;
  std::vector<Eigen::Matrix<double, R, 1>> wrench;
};

template <int R>
const Cases<R>& cases() {
  static const Cases<R> built = [] {
    Cases<R> c;
    c.geometry = testing::platform_geometry();
    std::mt19937_64 rng(R == 6 ? 31 : 32);
    std::uniform_real_distribution<double> tension(c.geometry.tension_min_n, c.geometry.tension_max_n);
    const testing::PoseSampler sampler;
    for (int n = 0; n < kCases; ++n) {
      const EffectorPose pose = sampler(c.geometry, rng);
      Eigen::Matrix<double, R, kStringCount> k;
      if constexpr (R == 6) {
        k = structure_matrix(c.geometry, pose);
      } else {
        k = structure_matrix_with_grasp(c.geometry, pose);
      }
      Tensions t;
      for (int i = 0; i < kStringCount; ++i) t(i) = tension(rng);
      c.structure.push_back(k);
      c.wrench.push_back(k * t);
    }
    return c;
  }();
  return built;
}

template <int R>
void BM_Optimal(benchmark::State& state) {
  const Cases<R>& c = cases<R>();
  const TensionDistributionModel model = make_tension_distribution_model(c.geometry);
  TensionDistributionData data;
  std::size_t n = 0;
  for (auto _ : state) {
    const TensionResult result = distribute_tension(model, data, c.structure[n], c.wrench[n]);
    benchmark::DoNotOptimize(result);
    n = (n + 1) % kCases;
  }
}

// A smooth closed 1 kHz trajectory (about 1 mm and 0.2 deg per step) with a
// wrench K t whose generating tensions vary smoothly in [Tmin, Tmax]: the
// case the warm start (previous active LP rows first) is meant for.
const Cases<6>& smooth_cases() {
  static const Cases<6> built = [] {
    Cases<6> c;
    c.geometry = testing::platform_geometry();
    const double mid = 0.5 * (c.geometry.tension_min_n + c.geometry.tension_max_n);
    const double half = 0.45 * (c.geometry.tension_max_n - c.geometry.tension_min_n);
    for (int n = 0; n < kCases; ++n) {
      const double phase = 2.0 * M_PI * n / kCases;
      EffectorPose pose;
      pose.position_m = Eigen::Vector3d(0.15 * std::sin(phase), 0.1 * std::sin(2 * phase), 0.1 * std::cos(phase));
      pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * std::sin(phase), Eigen::Vector3d(1, 1, 0).normalized()));
      pose.grasp_radius_m = 0.0625;
      const StructureMatrix6 k = structure_matrix(c.geometry, pose);
      Tensions t;
      for (int i = 0; i < kStringCount; ++i) t(i) = mid + half * std::sin((i + 1) * phase + 0.7 * i);
      c.structure.push_back(k);
      c.wrench.push_back(k * t);
    }
    return c;
  }();
  return built;
}

void BM_OptimalWarm(benchmark::State& state) {
  const Cases<6>& c = smooth_cases();
  const TensionDistributionModel model = make_tension_distribution_model(c.geometry);
  TensionDistributionData data;
  std::size_t n = 0;
  for (auto _ : state) {
    const TensionResult result = distribute_tension(model, data, c.structure[n], c.wrench[n]);
    benchmark::DoNotOptimize(result);
    n = (n + 1) % kCases;
  }
}

template <int R>
void BM_Glpk(benchmark::State& state) {
  const Cases<R>& c = cases<R>();
  testing::GlpkTensionLp glpk(R, c.geometry.tension_min_n, c.geometry.tension_max_n);
  std::size_t n = 0;
  for (auto _ : state) {
    const testing::GlpkSolution result = glpk.solve_min_max(c.structure[n], c.wrench[n]);
    benchmark::DoNotOptimize(result);
    n = (n + 1) % kCases;
  }
}

template <int R>
void BM_Pseudoinverse(benchmark::State& state) {
  const Cases<R>& c = cases<R>();
  const TensionDistributionModel model = make_tension_distribution_model(c.geometry);
  std::size_t n = 0;
  for (auto _ : state) {
    const TensionResult result = distribute_tension_pseudoinverse(model, c.structure[n], c.wrench[n]);
    benchmark::DoNotOptimize(result);
    n = (n + 1) % kCases;
  }
}

void BM_CableForwardKinematics(benchmark::State& state) {
  static const std::vector<StringArray> trajectory = [] {
    const Geometry g = testing::platform_geometry();
    std::vector<StringArray> lengths;
    for (int n = 0; n < kCases; ++n) {
      const double phase = 2.0 * M_PI * n / kCases;
      EffectorPose pose;
      pose.position_m = Eigen::Vector3d(0.15 * std::sin(phase), 0.1 * std::sin(2 * phase), 0.1 * std::cos(phase));
      pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * std::sin(phase), Eigen::Vector3d(1, 1, 0).normalized()));
      pose.grasp_radius_m = 0.0625 + 0.02 * std::sin(3 * phase);
      lengths.push_back(string_lengths(g, pose));
    }
    return lengths;
  }();
  const ForwardKinematicsModel model = make_forward_kinematics_model(testing::platform_geometry());
  ForwardKinematicsData data;
  benchmark::DoNotOptimize(solve_forward_kinematics(model, data, trajectory[0]));
  std::size_t n = 1;
  int failures = 0;
  for (auto _ : state) {
    const ForwardKinematicsResult result = solve_forward_kinematics(model, data, trajectory[n]);
    failures += result.status != ForwardKinematicsStatus::kConverged;
    benchmark::DoNotOptimize(result);
    n = (n + 1) % kCases;
  }
  if (failures > 0) state.SkipWithError("forward kinematics did not converge");
}

const bool registered = [] {
  benchmark::RegisterBenchmark("BM_CableForwardKinematics", BM_CableForwardKinematics);
  benchmark::RegisterBenchmark("BM_TensionDistribution/optimal", BM_Optimal<6>);
  benchmark::RegisterBenchmark("BM_TensionDistribution/optimal_warm", BM_OptimalWarm);
  benchmark::RegisterBenchmark("BM_TensionDistribution/glpk", BM_Glpk<6>);
  benchmark::RegisterBenchmark("BM_TensionDistribution/pseudoinverse", BM_Pseudoinverse<6>);
  benchmark::RegisterBenchmark("BM_TensionDistributionGrasp/optimal", BM_Optimal<7>);
  benchmark::RegisterBenchmark("BM_TensionDistributionGrasp/glpk", BM_Glpk<7>);
  benchmark::RegisterBenchmark("BM_TensionDistributionGrasp/pseudoinverse", BM_Pseudoinverse<7>);
  return true;
}();

}  // namespace
}  // namespace hx::tension

BENCHMARK_MAIN();
