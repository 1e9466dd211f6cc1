// Driver interface of the 8 actuating units: the device lifecycle every
// gateway shares (hx/core/device.h: configure → activate → read / write each
// cycle → deactivate), on the platform's reading and setpoint types.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "hx/cable_gateway/hand_trajectory.h"
#include "hx/cable_gateway/string_wrench.h"
#include "hx/core/config.h"
#include "hx/core/device.h"
#include "hx/tension/geometry.h"
#include "hx/tension/grasp_stop.h"

namespace hx::cable_gateway {

using tension::kStringCount;
using tension::StringArray;

enum class ControlMode : std::uint8_t {
  hybrid = 0,         // inner loop: PID on measured tension + encoder feed-forward
  position_only = 1,  // inner loop: stiff position servo on the encoder length
};

/// Per actuating unit, one code per cycle (the most severe condition).
enum class UnitStatus : std::uint8_t {
  ok = 0,
  string_slack = 1,            // measured tension below half of Tmin
  motor_force_saturated = 2,   // inner loop asked more than the motor gives
  force_sensor_saturated = 3,  // sensor at its range: tension unknown above it
  fault = 4,
};

using hx::ConfigureResult;
using hx::DriverStatus;

struct CableReading {
  std::int64_t stamp_ns = 0;  // acquisition time (sim: simulated time since configure)
  StringArray lengths_m{};    // from the encoders, string stretch compensated
  StringArray tensions_n{};   // force sensor reading / 2
  std::array<UnitStatus, kStringCount> unit_status{};
  /// The grasp stop force the inner loop applied in the last period (N, >= 0).
  double grasp_stop_force_n = 0.0;
  /// The tension each unit's inner loop was set to in the last period: the
  /// setpoint's tension plus its share of the grasp stop force, as the units
  /// themselves applied it (hx/cable/{platform}/state's commanded_n). A driver reports
  /// what its controllers used; the gateway never recomputes it.
  StringArray commanded_tensions_n{};
};

/// A grasp stop closed by the inner loop itself (hx/tension/grasp_stop.h):
/// the fingers cannot close below radius_m. The radius is estimated from
/// the reported string lengths with the solver's linear model about the
/// setpoint's lengths_m (the lengths of the pose the solver solved), and the
/// stop force g adds g * tension_per_grasp_n to the tensions (no net wrench).
struct GraspStop : tension::GraspStopParams {
  double reference_radius_m = 0.0;       // r_0: the radius at the setpoint's lengths_m
  StringArray radius_per_length{};       // dr/dl_i
  StringArray tension_per_grasp_n{};     // d_i >= 0
};

struct CableSetpoint {
  StringArray tensions_n{};
  /// The string lengths of the pose the tension solver solved: the reference
  /// of position_only mode and the point about which the grasp stop's model
  /// is linearised (reported lengths, stretch compensated).
  StringArray lengths_m{};
  ControlMode mode = ControlMode::hybrid;
  GraspStop grasp_stop;
  /// When the state these lengths were solved from was published
  /// (CLOCK_MONOTONIC; 0: unknown), and how old it is at this cycle (set by
  /// the gateway each cycle). Position-only control moves its reference on
  /// by the strings' own measured velocity times that age, so that a
  /// reference one process loop old does not drag the hand back.
  std::int64_t reference_stamp_ns = 0;
  double reference_age_s = 0.0;
};

/// What every driver needs to know about the platform (config/cable/platform.yaml).
struct Platform {
  tension::Geometry geometry;
  tension::LengthEncoder encoder;
};
/// Reads the frame, tension, grasp_radius and encoder sections. Throws
/// hx::ConfigError naming file:line.
Platform load_platform(const hx::ConfigNode& node);

/// Everything a simulation knows and a real device would not (the sim
/// driver's ground_truth(); hx/cable/{platform}/sim_truth).
struct SimDiagnostics {
  double sim_time_s = 0.0;
  tension::EffectorPose hand_pose;
  Eigen::Vector3d hand_velocity_mps = Eigen::Vector3d::Zero();
  HandTarget reference;
  StringWrench felt;                   // strings on the hand
  StringArray true_tensions_n{};
  StringArray free_lengths_m{};        // paid-out, unstretched
  StringArray geometric_lengths_m{};
  StringArray motor_forces_n{};        // inner loop output
  double grasp_stop_force_n = 0.0;     // inner loop's local grasp stop (0: none / not touching)
  double grasp_stop_radius_estimate_m = 0.0;
};

/// A driver of the 8 units on a platform (given at construction). write()
/// takes a setpoint that CommandGuard has checked; deactivate() leaves every
/// string at Tmin under tension control.
using CableDriver = hx::DeviceDriver<CableReading, CableSetpoint, SimDiagnostics>;

}  // namespace hx::cable_gateway
