// Actuating-unit model: motor inertia, encoder quantization, force sensor
// (x2, saturation), string elasticity, and the strings' wrench checked
// against virtual work on hx_tension's string lengths.
#include "hx/cable_gateway/actuating_unit.h"
#include "hx/cable_gateway/string_wrench.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

namespace hx::cable_gateway {
namespace {

TEST(ActuatingUnitTest, ReflectedMassFromRotorAndPulley) {  // (J_rotor + J_pulley) / r^2
  MotorParams motor;
  EXPECT_NEAR(motor.reflected_mass_kg(), 2.5e-6 / (0.0075 * 0.0075), 1e-12);
  EXPECT_NEAR(motor.reflected_mass_kg(), 0.0444, 1e-4);
  EXPECT_NEAR(motor.max_torque_nm(), 0.225, 1e-12);
}

TEST(ActuatingUnitTest, EncoderQuantizationStep) {  // one count = pi d / 500
  tension::LengthEncoder encoder;  // 500 counts, 10 mm pulley
  const double q = encoder.length_quantum_m();
  EXPECT_NEAR(q, M_PI * 0.010 / 500.0, 1e-15);
  EXPECT_EQ(encoder_count(encoder, 0.0), 0);
  EXPECT_EQ(encoder_count(encoder, 3.5 * q), 3);
  EXPECT_EQ(encoder_count(encoder, -0.5 * q), -1);
  EXPECT_EQ(encoder_count(encoder, M_PI * 0.010), 500);  // one turn of the pulley (+-1 for rounding)
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> change(-2.0, 2.0);
  for (int k = 0; k < 1000; ++k) {
    const double c = change(rng);
    const double measured = static_cast<double>(encoder_count(encoder, c)) * q;
    ASSERT_LE(measured, c + 1e-12);
    ASSERT_GT(measured, c - q);
  }
}

TEST(ActuatingUnitTest, ForceSensorReadsTwiceTheTensionAndSaturates) {  // paper sec. 5
  ForceSensorParams sensor;
  EXPECT_DOUBLE_EQ(force_sensor_reading(sensor, 10.0, 0.0), 20.0);
  EXPECT_DOUBLE_EQ(force_sensor_reading(sensor, 10.0, 0.3), 20.3);
  EXPECT_DOUBLE_EQ(force_sensor_reading(sensor, 62.5, 0.0), 125.0);
  EXPECT_DOUBLE_EQ(force_sensor_reading(sensor, 80.0, 0.0), 125.0);
  EXPECT_TRUE(force_sensor_saturated(sensor, force_sensor_reading(sensor, 80.0, 0.0)));
  EXPECT_FALSE(force_sensor_saturated(sensor, force_sensor_reading(sensor, 30.0, 0.0)));
}

TEST(ActuatingUnitTest, StringElasticityAndSlack) {  // T = EA (l - l0) / l0, 0 when slack
  StringParams string;
  string.axial_stiffness_n = 20000.0;
  string.axial_damping_n_s = 0.0;
  EXPECT_DOUBLE_EQ(string_tension(string, 1.0, 0.999, 0.0), 0.0);
  EXPECT_NEAR(string_tension(string, 1.0, 1.0005, 0.0), 10.0, 1e-9);
  EXPECT_NEAR(string_tension(string, 0.5, 0.50025, 0.0), 10.0, 1e-9);
  string.axial_damping_n_s = 10.0;
  EXPECT_NEAR(string_tension(string, 1.0, 1.0005, 0.1), 11.0, 1e-9);
  EXPECT_DOUBLE_EQ(string_tension(string, 1.0, 1.0005, -10.0), 0.0);  // never pushes
}

/// Generalised force by virtual work: -sum t_i dl_i/dq (strings pull to shorten).
double virtual_work_force(const tension::Geometry& g, const tension::EffectorPose& pose,
                          const tension::StringArray& t, const std::function<tension::EffectorPose(double)>& move) {
  const double h = 1e-6;
  const auto plus = tension::string_lengths(g, move(h));
  const auto minus = tension::string_lengths(g, move(-h));
  double f = 0.0;
  for (int i = 0; i < tension::kStringCount; ++i) f -= t[i] * (plus[i] - minus[i]) / (2 * h);
  return f;
}

TEST(StringWrenchTest, BalancedAtCentreWithEqualTensions) {  // symmetric structure
  const auto g = tension::make_geometry(0.5, 0.5, 0.5, 1.0, 30.0, 0.04, 0.085);
  tension::EffectorPose pose;
  pose.grasp_radius_m = 0.085;
  tension::StringArray t;
  t.fill(5.0);
  const StringWrench w = string_wrench(g, pose, t);
  EXPECT_LT(w.force_n.norm(), 1e-12);
  EXPECT_LT(w.moment_nm.norm(), 1e-12);
  EXPECT_GT(w.grasp_force_n, 0.0);  // strings open the hand
}

TEST(StringWrenchTest, MatchesVirtualWorkRandomized) {  // independent reference, fixed seed
  const auto g = tension::make_geometry(0.5, 0.6, 0.45, 1.0, 30.0, 0.04, 0.085);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), tension(1.0, 30.0), radius(0.04, 0.085);
  for (int trial = 0; trial < 50; ++trial) {
    tension::EffectorPose pose;
    pose.position_m = 0.15 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * unit(rng), Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized()));
    pose.grasp_radius_m = radius(rng);
    tension::StringArray t;
    for (double& v : t) v = tension(rng);
    const StringWrench w = string_wrench(g, pose, t);
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
      const double f = virtual_work_force(g, pose, t, [&](double h) {
        auto p = pose;
        p.position_m += h * e;
        return p;
      });
      EXPECT_NEAR(w.force_n[axis], f, 1e-5 * (1.0 + std::abs(f)));
      const double m = virtual_work_force(g, pose, t, [&](double h) {
        auto p = pose;
        p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(h, e)) * pose.orientation;
        return p;
      });
      EXPECT_NEAR(w.moment_nm[axis], m, 1e-5 * (1.0 + std::abs(m)));
    }
    const double grasp = virtual_work_force(g, pose, t, [&](double h) {
      auto p = pose;
      p.grasp_radius_m += h;
      return p;
    });
    EXPECT_NEAR(w.grasp_force_n, grasp, 1e-5 * (1.0 + std::abs(grasp)));
  }
}

}  // namespace
}  // namespace hx::cable_gateway
