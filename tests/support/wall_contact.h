// The string platform's wall contact (issue 3's wall scenario), judged the
// same way wherever it runs: cable_scenario_test (one platform, observed by
// the test) and two_people_test (two platforms across hosts, from the
// workstation's recording). The simulated user's hand, its radius locked at
// 85 mm, moves along +x at 0.1 m/s into the +x wall of the demo scene
// (config/cable/demo_env.yaml) and pushes 10 N once there; the figures come
// from what only the simulation knows (hx/cable/{platform}/sim_truth: the
// hand pose and radius, the net string force on the hand).
#pragma once

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "hx/cable.h"

namespace hx::test {

/// The arm's reference stops at the wall (overshoot 0): the contact force is
/// the push minus the arm's stiffness times the penetration.
struct WallSetup {
  double radius_m = 0.085;
  double push_n = 10.0;
  double speed_mps = 0.1;
  double start_x_m = -0.05;
  double touch_x_m = 0.0;  // centre x at which the hand's sphere touches the wall
  /// As a sim.hand.trajectory mapping (gateway/cable/src/hand_trajectory.cc).
  std::string trajectory() const {
    char text[256];
    std::snprintf(text, sizeof(text),
                  "{type: wall_push, position_m: [%.4f, 0, 0], grasp_radius_m: %.4f, wall_x_m: %.6f, speed_mps: %.3f, "
                  "push_force_n: %.2f, overshoot_m: 0}",
                  start_x_m, radius_m, touch_x_m, speed_mps, push_n);
    return text;
  }
  /// Simulation time at which the hand reaches the wall.
  double reach_s() const { return (touch_x_m - start_x_m) / speed_mps; }
};

/// The push into the +x wall of a scene whose walls are `half_width_x_m` from
/// its centre: the hand is a sphere of the grasp radius, its surface reaches
/// the wall when its centre is at half width - r.
inline WallSetup wall_setup(double half_width_x_m) {
  WallSetup w;
  w.touch_x_m = half_width_x_m - w.radius_m;
  return w;
}

/// The push a wall_push trajectory file describes (config/cable/trajectories/wall_push.yaml).
inline WallSetup wall_setup_from(const YAML::Node& trajectory) {
  WallSetup w;
  w.start_x_m = trajectory["position_m"][0].as<double>();
  w.radius_m = trajectory["grasp_radius_m"].as<double>();
  w.touch_x_m = trajectory["wall_x_m"].as<double>();
  w.speed_mps = trajectory["speed_mps"].as<double>();
  w.push_n = trajectory["push_force_n"].as<double>();
  return w;
}

struct WallFigures {
  double first_command_s = -1, contact_s = -1;
  double max_penetration_m = 0, steady_max_penetration_m = -1, steady_mean_penetration_m = 0, steady_x_p2p_m = 0;
  double steady_felt_mean_n = 0, steady_felt_std_n = 0, steady_speed_max_mps = 0;
  double radius_min_m = 1, radius_max_m = 0;
  std::size_t steady_samples = 0;
  uint64_t timeouts = 0;  // the gateway's safety timeouts in the run (the caller's to count)
};

/// A run's figures from its sim-truth samples, in any order: those from the
/// first accepted command up to `end_s` of simulation; "steady" is the last
/// `steady_s` of them.
class WallContact {
 public:
  WallContact(const WallSetup& w, double first_command_s, double end_s, double steady_s)
      : w_(w), end_s_(end_s), steady_from_s_(end_s - steady_s) {
    f_.first_command_s = first_command_s;
  }
  void add(const hx::CableSimTruth& t) {
    const double time = t.sim_time_s();
    if (f_.first_command_s < 0 || time < f_.first_command_s || time > end_s_) return;
    const double x = t.platform_from_hand().position().x();
    const double penetration = x - w_.touch_x_m;
    if (penetration > 0.0 && (f_.contact_s < 0 || time < f_.contact_s)) f_.contact_s = time;
    f_.max_penetration_m = std::max(f_.max_penetration_m, penetration);
    f_.radius_min_m = std::min(f_.radius_min_m, t.hand_grasp_radius_m());
    f_.radius_max_m = std::max(f_.radius_max_m, t.hand_grasp_radius_m());
    if (time < steady_from_s_) return;
    const double felt_x = t.felt_force_n().x();
    const hx::Vector3& v = t.hand_velocity();
    f_.steady_max_penetration_m = std::max(f_.steady_max_penetration_m, penetration);
    penetration_sum_ += penetration;
    x_min_ = std::min(x_min_, x);
    x_max_ = std::max(x_max_, x);
    felt_sum_ += felt_x;
    felt_sum2_ += felt_x * felt_x;
    const double speed = std::sqrt(v.x() * v.x() + v.y() * v.y() + v.z() * v.z());
    f_.steady_speed_max_mps = std::max(f_.steady_speed_max_mps, speed);
    ++f_.steady_samples;
  }
  WallFigures figures() const {
    WallFigures f = f_;
    if (f.steady_samples == 0) return f;
    const double n = static_cast<double>(f.steady_samples);
    f.steady_mean_penetration_m = penetration_sum_ / n;
    f.steady_x_p2p_m = x_max_ - x_min_;
    f.steady_felt_mean_n = felt_sum_ / n;
    f.steady_felt_std_n = std::sqrt(std::max(0.0, felt_sum2_ / n - f.steady_felt_mean_n * f.steady_felt_mean_n));
    return f;
  }

 private:
  WallSetup w_;
  double end_s_, steady_from_s_;
  WallFigures f_;
  double penetration_sum_ = 0, x_min_ = 1e9, x_max_ = -1e9, felt_sum_ = 0, felt_sum2_ = 0;
};

/// The figures, as `[LABEL] ...` lines; `wall_k` and `half_width_x_m` are the scene's.
inline void print_wall_figures(const std::string& label, const WallSetup& w, const WallFigures& f, double wall_k,
                               double half_width_x_m, double steady_s) {
  const double k_arm = 2000.0;  // the simulated arm (config/cable/gateway.yaml, sim.hand.stiffness_n_per_m)
  std::printf("[%s] wall k %.0f N/m, push %.1f N, touch at x = %.4f m (sphere r %.3f m at the x = %.3f m wall); "
              "first command %.3f s, contact %.3f s\n",
              label.c_str(), wall_k, w.push_n, w.touch_x_m, w.radius_m, half_width_x_m, f.first_command_s, f.contact_s);
  std::printf("[%s] penetration: max %.3f mm (incl. the impact), steady (last %.0f s) max %.3f mm mean %.3f mm "
              "(static prediction push/(k_wall + k_arm) = %.3f mm); x peak-to-peak %.4f mm; felt x mean %.3f N std "
              "%.4f N; speed max %.4f m/s; radius %.2f-%.2f mm; %zu samples; safety timeouts %llu\n",
              label.c_str(), f.max_penetration_m * 1e3, steady_s, f.steady_max_penetration_m * 1e3,
              f.steady_mean_penetration_m * 1e3, w.push_n / (wall_k + k_arm) * 1e3, f.steady_x_p2p_m * 1e3,
              f.steady_felt_mean_n, f.steady_felt_std_n, f.steady_speed_max_mps, f.radius_min_m * 1e3,
              f.radius_max_m * 1e3, f.steady_samples, static_cast<unsigned long long>(f.timeouts));
}

/// The loop closed before the hand reached the wall (else it met no wall).
inline void expect_loop_closed_before_contact(const WallSetup& w, const WallFigures& f, const std::string& context) {
  EXPECT_GE(f.first_command_s, 0.0) << "no command reached the gateway\n" << context;
  EXPECT_LT(f.first_command_s, w.reach_s() - 0.3) << "the loop closed too late: the hand reached the wall before\n"
                                                   << context;
}

/// The wall holds the hand: in contact and pushing at the end, the steady
/// penetration at most `max_steady_penetration_m`, no sustained oscillation,
/// the radius at its 85 mm stop. Over >= 90 % of the 2 s window's samples.
inline void expect_wall_holds(const WallFigures& f, double max_steady_penetration_m, const std::string& who) {
  ASSERT_GT(f.steady_samples, 1800u) << who;
  EXPECT_GT(f.contact_s, 0.0) << who << ": the hand never touched the wall";
  EXPECT_GT(f.steady_mean_penetration_m, 0.0) << who << ": not pushing into the wall at the end";
  EXPECT_LE(f.steady_max_penetration_m, max_steady_penetration_m) << who;
  // No sustained oscillation: still against the wall, steady contact force.
  EXPECT_LT(f.steady_x_p2p_m, 0.5e-3) << who;
  // One 62.8 um encoder count of forward-kinematics position noise is ~1 N of
  // wall force at 15 kN/m; an oscillating wall (40 kN/m) shows a std of ~12 N.
  EXPECT_LT(f.steady_felt_std_n, 0.5) << who;
  EXPECT_LT(f.steady_felt_mean_n, -5.0) << who << ": the wall pushes back (-x) with most of the 10 N";
  EXPECT_GE(f.radius_min_m, 0.084) << who;
  EXPECT_LE(f.radius_max_m, 0.086) << who;
}

}  // namespace hx::test
