#include "hx/tension/forward_kinematics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "test_support.h"

namespace hx::tension {
namespace {

using Status = ForwardKinematicsStatus;

StringArray quantized(const StringArray& lengths, double quantum) {
  StringArray out{};
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = quantum * std::round(lengths[i] / quantum);
  return out;
}

double max_length_error(const Geometry& g, const EffectorPose& pose, const StringArray& measured) {
  const StringArray lengths = string_lengths(g, pose);
  double worst = 0.0;
  for (std::size_t i = 0; i < lengths.size(); ++i) worst = std::max(worst, std::abs(lengths[i] - measured[i]));
  return worst;
}

// Hand case: the lengths of the centre pose give back the centre pose.
TEST(ForwardKinematicsTest, CentrePose) {
  const Geometry g = testing::platform_geometry();
  const ForwardKinematicsModel model = make_forward_kinematics_model(g);
  ForwardKinematicsData data;
  EffectorPose truth;
  truth.grasp_radius_m = 0.07;
  const auto result = solve_forward_kinematics(model, data, string_lengths(g, truth));
  ASSERT_EQ(result.status, Status::kConverged) << to_string(result.status);
  EXPECT_LT((result.pose.position_m - truth.position_m).norm(), 1e-12);
  EXPECT_NEAR(result.pose.grasp_radius_m, 0.07, 1e-12);
  EXPECT_LT(testing::angle_between(result.pose.orientation, truth.orientation), 1e-10);
}

// Noise-free lengths, 2000 random workspace poses, cold start: re-computed
// lengths match within 1e-9 m and the pose is the true one.
TEST(ForwardKinematicsTest, NoiseFreeColdStart) {
  const Geometry g = testing::platform_geometry();
  const ForwardKinematicsModel model = make_forward_kinematics_model(g);
  std::mt19937_64 rng(11);
  const testing::PoseSampler sampler;
  int worst_iterations = 0;
  for (int n = 0; n < 2000; ++n) {
    const EffectorPose truth = sampler(g, rng);
    const StringArray lengths = string_lengths(g, truth);
    ForwardKinematicsData data;  // no warm start
    const auto result = solve_forward_kinematics(model, data, lengths);
    ASSERT_EQ(result.status, Status::kConverged) << "pose " << n << ": " << to_string(result.status);
    EXPECT_LT(max_length_error(g, result.pose, lengths), 1e-9) << "pose " << n;
    EXPECT_LT((result.pose.position_m - truth.position_m).norm(), 1e-8) << "pose " << n;
    EXPECT_NEAR(result.pose.grasp_radius_m, truth.grasp_radius_m, 1e-8);
    EXPECT_LT(testing::angle_between(result.pose.orientation, truth.orientation), 1e-7);
    worst_iterations = std::max(worst_iterations, result.iterations);
  }
  RecordProperty("worst_iterations", worst_iterations);
}

// Warm start along a trajectory (3 m/s at 1 kHz: 3 mm, ~0.3 deg per step):
// converges in a few iterations to 1e-9 m.
TEST(ForwardKinematicsTest, WarmStartTrajectory) {
  const Geometry g = testing::platform_geometry();
  const ForwardKinematicsModel model = make_forward_kinematics_model(g);
  ForwardKinematicsData data;
  std::mt19937_64 rng(12);
  std::normal_distribution<double> step(0.0, 1.0);
  EffectorPose truth;
  truth.grasp_radius_m = 0.06;
  set_warm_start(data, truth);
  int worst_iterations = 0;
  for (int n = 0; n < 2000; ++n) {
    EffectorPose next = truth;
    next.position_m += 0.003 / std::sqrt(3.0) * Eigen::Vector3d(step(rng), step(rng), step(rng));
    next.position_m = next.position_m.cwiseMax(-0.2).cwiseMin(0.2);
    const Eigen::Vector3d w = 0.005 * Eigen::Vector3d(step(rng), step(rng), step(rng));
    next.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized())) * truth.orientation;
    if (testing::angle_between(next.orientation, Eigen::Quaterniond::Identity()) > 0.6) {
      next.orientation = truth.orientation;
    }
    next.grasp_radius_m = std::clamp(truth.grasp_radius_m + 0.0005 * step(rng), g.grasp_radius_min_m,
                                     g.grasp_radius_max_m);
    truth = next;
    const StringArray lengths = string_lengths(g, truth);
    const auto result = solve_forward_kinematics(model, data, lengths);
    ASSERT_EQ(result.status, Status::kConverged) << "step " << n;
    EXPECT_LT(max_length_error(g, result.pose, lengths), 1e-9);
    worst_iterations = std::max(worst_iterations, result.iterations);
  }
  EXPECT_LE(worst_iterations, 6);
}

// 500-count encoder on a 10 mm pulley (quantum pi*0.01/500 = 62.8 um,
// one count per hole as in the paper): position error <= 0.1 mm on 2000
// random workspace poses (warm started from the true pose's neighbourhood).
TEST(ForwardKinematicsTest, EncoderQuantizationPositionError) {
  const Geometry g = testing::platform_geometry();
  const LengthEncoder encoder = load_length_encoder(hx::load_config(testing::platform_file()));
  const double quantum = encoder.length_quantum_m();
  ASSERT_NEAR(quantum, 62.83e-6, 0.01e-6);
  const ForwardKinematicsModel model = make_forward_kinematics_model(g);
  std::mt19937_64 rng(13);
  const testing::PoseSampler sampler;
  std::vector<double> position_error, angle_error, radius_error;
  for (int n = 0; n < 2000; ++n) {
    const EffectorPose truth = sampler(g, rng);
    ForwardKinematicsData data;
    const auto result = solve_forward_kinematics(model, data, quantized(string_lengths(g, truth), quantum));
    ASSERT_EQ(result.status, Status::kConverged) << "pose " << n;
    EXPECT_LT(result.rms_residual_m, quantum);  // consistent lengths: residual below one count
    position_error.push_back((result.pose.position_m - truth.position_m).norm());
    angle_error.push_back(testing::angle_between(result.pose.orientation, truth.orientation));
    radius_error.push_back(std::abs(result.pose.grasp_radius_m - truth.grasp_radius_m));
  }
  const double worst_position = *std::max_element(position_error.begin(), position_error.end());
  EXPECT_LE(worst_position, 1e-4);
  RecordProperty("worst_position_error_um", static_cast<int>(worst_position * 1e6));
  RecordProperty("worst_angle_error_mrad",
                 static_cast<int>(*std::max_element(angle_error.begin(), angle_error.end()) * 1e3));
  RecordProperty("worst_radius_error_um",
                 static_cast<int>(*std::max_element(radius_error.begin(), radius_error.end()) * 1e6));
  std::printf("quantum %.1f um: worst position error %.1f um, angle %.2f mrad, radius %.1f um\n",
              quantum * 1e6, worst_position * 1e6,
              *std::max_element(angle_error.begin(), angle_error.end()) * 1e3,
              *std::max_element(radius_error.begin(), radius_error.end()) * 1e6);
}

// Failure is reported, never a silent pose.
TEST(ForwardKinematicsTest, ReportsNonFiniteInput) {
  const Geometry g = testing::platform_geometry();
  const ForwardKinematicsModel model = make_forward_kinematics_model(g);
  ForwardKinematicsData data;
  EffectorPose truth;
  truth.grasp_radius_m = 0.06;
  StringArray lengths = string_lengths(g, truth);
  lengths[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solve_forward_kinematics(model, data, lengths).status, Status::kNonFiniteInput);
  lengths[3] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(solve_forward_kinematics(model, data, lengths).status, Status::kNonFiniteInput);
}

TEST(ForwardKinematicsTest, ReportsNegativeLengthsUnreachable) {
  const Geometry g = testing::platform_geometry();
  const ForwardKinematicsModel model = make_forward_kinematics_model(g);
  ForwardKinematicsData data;
  EffectorPose truth;
  truth.grasp_radius_m = 0.06;
  StringArray lengths = string_lengths(g, truth);
  lengths[0] = -0.1;
  EXPECT_EQ(solve_forward_kinematics(model, data, lengths).status, Status::kUnreachable);
}

// Lengths that no pose fits. One string 5 cm too long (slipped) is
// detectable only through the single redundant equation, whose sensitivity
// to that string depends on the pose: it must be flagged in most poses, and
// whenever it is not, the reported residual must be honest and the pose
// must fit the lengths within the accepted residual. Gross cases (all
// strings too short to meet, or far too long) are always flagged.
TEST(ForwardKinematicsTest, ReportsInconsistentLengthsUnreachable) {
  const Geometry g = testing::platform_geometry();
  const ForwardKinematicsModel model = make_forward_kinematics_model(g);
  std::mt19937_64 rng(14);
  const testing::PoseSampler sampler;
  int flagged = 0;
  const int cases = 400;
  for (int n = 0; n < cases; ++n) {
    const EffectorPose truth = sampler(g, rng);
    ForwardKinematicsData data;
    set_warm_start(data, truth);
    StringArray lengths = string_lengths(g, truth);
    lengths[static_cast<std::size_t>(n % kStringCount)] += 0.05;
    const auto result = solve_forward_kinematics(model, data, lengths);
    if (result.status != Status::kConverged) {
      ++flagged;
      // The warm start is kept and returned.
      EXPECT_LT((result.pose.position_m - truth.position_m).norm(), 1e-12);
      EXPECT_TRUE(data.has_warm_start);
    } else {
      const StringArray fitted = string_lengths(g, result.pose);
      double sum = 0.0;
      for (std::size_t i = 0; i < fitted.size(); ++i) sum += std::pow(fitted[i] - lengths[i], 2);
      EXPECT_NEAR(std::sqrt(sum / kStringCount), result.rms_residual_m, 1e-12);
      EXPECT_LE(result.rms_residual_m, model.options.max_rms_residual_m);
    }
  }
  std::printf("one string +5 cm: %d of %d flagged\n", flagged, cases);
  EXPECT_GE(flagged, cases * 9 / 10);
  ForwardKinematicsData data;
  StringArray short_lengths;
  short_lengths.fill(0.2);  // the anchors are 0.87 m from the centre
  EXPECT_NE(solve_forward_kinematics(model, data, short_lengths).status, Status::kConverged);
  StringArray long_lengths;
  long_lengths.fill(3.0);
  EXPECT_NE(solve_forward_kinematics(model, data, long_lengths).status, Status::kConverged);
  EXPECT_FALSE(data.has_warm_start);
}

// Bounded iterations: a one-iteration budget is reported, not hidden.
TEST(ForwardKinematicsTest, ReportsMaxIterations) {
  const Geometry g = testing::platform_geometry();
  ForwardKinematicsOptions options;
  options.max_iterations = 1;
  const ForwardKinematicsModel model = make_forward_kinematics_model(g, options);
  ForwardKinematicsData data;
  EffectorPose truth;
  truth.position_m = Eigen::Vector3d(0.15, -0.1, 0.12);
  truth.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()));
  truth.grasp_radius_m = 0.08;
  const auto result = solve_forward_kinematics(model, data, string_lengths(g, truth));
  EXPECT_EQ(result.status, Status::kMaxIterations);
  // One iteration per cold-start seed (identity + 6 orientations).
  EXPECT_EQ(result.iterations, 1 + ForwardKinematicsModel::kColdStartOrientations);
  EXPECT_FALSE(data.has_warm_start);
}

}  // namespace
}  // namespace hx::tension
