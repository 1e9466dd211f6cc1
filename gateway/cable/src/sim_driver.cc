#include "hx/cable_gateway/sim_driver.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace hx::cable_gateway {

namespace {

bool is_integer_ratio(double a, double b) {
  const double ratio = a / b;
  return ratio >= 1.0 - 1e-9 && std::abs(ratio - std::round(ratio)) < 1e-9;
}

bool all_finite(const StringArray& values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace

SimParams load_sim_params(const hx::ConfigNode& node, const Platform& platform) {
  node.expect_only_keys({"seed", "cycle_rate_hz", "physics_rate_hz", "stretch_compensation", "motor", "force_sensor",
                         "string", "controller", "hand"});
  SimParams p;
  p.seed = static_cast<std::uint64_t>(node.get_in_range_or<int>("seed", 0, 1 << 30, 1));
  p.cycle_rate_hz = node.get_in_range_or<double>("cycle_rate_hz", 10.0, 10000.0, p.cycle_rate_hz);
  p.physics_rate_hz = node.get_in_range_or<double>("physics_rate_hz", 100.0, 1e6, p.physics_rate_hz);
  p.stretch_compensation = node.get_or<bool>("stretch_compensation", p.stretch_compensation);
  p.unit = load_actuating_unit(node, platform.encoder);
  if (auto c = node.optional_child("controller")) p.controller = load_inner_loop_params(*c);
  if (!is_integer_ratio(p.controller.rate_hz, p.cycle_rate_hz)) {
    node.fail("controller.rate_hz (" + std::to_string(p.controller.rate_hz) + ") must be a multiple of cycle_rate_hz (" +
              std::to_string(p.cycle_rate_hz) + ")");
  }
  if (!is_integer_ratio(p.physics_rate_hz, p.controller.rate_hz)) {
    node.fail("physics_rate_hz (" + std::to_string(p.physics_rate_hz) + ") must be a multiple of controller.rate_hz (" +
              std::to_string(p.controller.rate_hz) + ")");
  }
  if (auto h = node.optional_child("hand")) {
    h->expect_only_keys({"mass_kg", "stiffness_n_per_m", "damping_n_s_per_m", "rotational_inertia_kg_m2",
                         "rotational_stiffness_nm_per_rad", "rotational_damping_nm_s_per_rad", "grasp_mass_kg",
                         "grasp_stiffness_n_per_m", "grasp_damping_n_s_per_m", "trajectory"});
    HandImpedance& i = p.hand;
    i.mass_kg = h->get_in_range_or<double>("mass_kg", 0.01, 100.0, i.mass_kg);
    i.stiffness_n_per_m = h->get_in_range_or<double>("stiffness_n_per_m", 0.0, 1e5, i.stiffness_n_per_m);
    i.damping_n_s_per_m = h->get_in_range_or<double>("damping_n_s_per_m", 0.0, 1e4, i.damping_n_s_per_m);
    i.rotational_inertia_kg_m2 = h->get_in_range_or<double>("rotational_inertia_kg_m2", 1e-5, 10.0, i.rotational_inertia_kg_m2);
    i.rotational_stiffness_nm_per_rad =
        h->get_in_range_or<double>("rotational_stiffness_nm_per_rad", 0.0, 1e4, i.rotational_stiffness_nm_per_rad);
    i.rotational_damping_nm_s_per_rad =
        h->get_in_range_or<double>("rotational_damping_nm_s_per_rad", 0.0, 1e3, i.rotational_damping_nm_s_per_rad);
    i.grasp_mass_kg = h->get_in_range_or<double>("grasp_mass_kg", 1e-3, 10.0, i.grasp_mass_kg);
    i.grasp_stiffness_n_per_m = h->get_in_range_or<double>("grasp_stiffness_n_per_m", 0.0, 1e5, i.grasp_stiffness_n_per_m);
    i.grasp_damping_n_s_per_m = h->get_in_range_or<double>("grasp_damping_n_s_per_m", 0.0, 1e4, i.grasp_damping_n_s_per_m);
  }
  return p;
}

SimCableDriver::SimCableDriver(const Platform& platform, std::unique_ptr<HandTrajectory> trajectory)
    : trajectory_(std::move(trajectory)), platform_(platform) {}

ConfigureResult SimCableDriver::configure(const hx::ConfigNode& driver_config) {
  try {
    const SimParams params = load_sim_params(driver_config, platform_);
    if (!trajectory_) {
      const hx::ConfigNode hand = driver_config.child("hand");
      trajectory_ = load_hand_trajectory(hand.child("trajectory"));
    }
    return configure(params);
  } catch (const std::exception& e) {
    configured_ = false;
    return {false, e.what()};
  }
}

InnerLoopParams unit_inner_loop_params(const SimParams& params) {
  // The inner loop runs on this unit's sensors: same motor limit, string and length convention.
  InnerLoopParams loop = params.controller;
  loop.max_force_n = params.unit.motor.max_force_n;
  loop.axial_stiffness_n = params.unit.string.axial_stiffness_n;
  loop.stretch_compensation = params.stretch_compensation;
  return loop;
}

ConfigureResult SimCableDriver::configure(const SimParams& params) {
  const Platform& platform = platform_;
  configured_ = false;
  if (!trajectory_) return {false, "sim driver: no hand trajectory"};
  if (!is_integer_ratio(params.controller.rate_hz, params.cycle_rate_hz) ||
      !is_integer_ratio(params.physics_rate_hz, params.controller.rate_hz)) {
    return {false, "sim driver: physics_rate_hz / controller.rate_hz / cycle_rate_hz must be integer multiples"};
  }
  params_ = params;
  params_.controller = unit_inner_loop_params(params);
  inner_steps_per_cycle_ = static_cast<int>(std::round(params.controller.rate_hz / params.cycle_rate_hz));
  substeps_per_inner_ = static_cast<int>(std::round(params.physics_rate_hz / params.controller.rate_hz));
  rng_.seed(params.seed);
  unit_normal_.reset();
  loop_ = std::make_unique<InnerLoop>(params_.controller);
  step_count_ = 0;

  // Start at rest at the reference's first pose, strings taut at Tmin.
  const HandTarget start = trajectory_->sample(0.0);
  hand_pose_ = start.pose;
  hand_pose_.grasp_radius_m = std::clamp(hand_pose_.grasp_radius_m, platform.geometry.grasp_radius_min_m,
                                         platform.geometry.grasp_radius_max_m);
  previous_reference_pose_ = start.pose;
  hand_velocity_mps_.setZero();
  hand_angular_velocity_.setZero();
  grasp_rate_mps_ = 0.0;
  const StringArray lengths = tension::string_lengths(platform.geometry, hand_pose_);
  const double ea = params.unit.string.axial_stiffness_n;
  for (int s = 0; s < kStringCount; ++s) {
    payout_m_[s] = lengths[s] / (1.0 + platform.geometry.tension_min_n / ea);
    home_payout_m_[s] = payout_m_[s];
    payout_velocity_mps_[s] = 0.0;
    previous_geometric_m_[s] = lengths[s];
  }
  setpoint_ = CableSetpoint{};
  setpoint_.tensions_n.fill(platform.geometry.tension_min_n);
  setpoint_.lengths_m = lengths;
  diagnostics_ = SimDiagnostics{};
  diagnostics_.hand_pose = hand_pose_;
  diagnostics_.reference = start;
  diagnostics_.geometric_lengths_m = lengths;
  diagnostics_.free_lengths_m = payout_m_;
  for (int s = 0; s < kStringCount; ++s) {
    diagnostics_.true_tensions_n[s] = string_tension(params.unit.string, payout_m_[s], lengths[s], 0.0);
  }
  diagnostics_.felt = string_wrench(platform.geometry, hand_pose_, diagnostics_.true_tensions_n);
  sample_sensors();
  loop_->reset(encoder_lengths_m_);
  configured_ = true;
  return {true, ""};
}

void SimCableDriver::sample_sensors() {
  const ActuatingUnitModel& unit = params_.unit;
  const double quantum = unit.encoder.length_quantum_m();
  for (int s = 0; s < kStringCount; ++s) {
    const double true_tension = diagnostics_.true_tensions_n[s];
    const double noise = unit.force_sensor.noise_sigma_n * unit_normal_(rng_);
    sensor_readings_n_[s] = force_sensor_reading(unit.force_sensor, true_tension, noise);
    measured_tensions_n_[s] = 0.5 * sensor_readings_n_[s];
    const std::int64_t count = encoder_count(unit.encoder, payout_m_[s] - home_payout_m_[s]);
    encoder_lengths_m_[s] = home_payout_m_[s] + static_cast<double>(count) * quantum;
  }
}

void SimCableDriver::physics_step(double dt_s) {
  const ActuatingUnitModel& unit = params_.unit;
  const HandImpedance& hand = params_.hand;
  const tension::Geometry& geometry = platform_.geometry;
  const double t_s = static_cast<double>(step_count_) * dt_s;

  // Strings.
  const StringArray lengths = tension::string_lengths(geometry, hand_pose_);
  StringArray tensions{};
  const double mass = unit.motor.reflected_mass_kg();
  for (int s = 0; s < kStringCount; ++s) {
    const double length_rate = (lengths[s] - previous_geometric_m_[s]) / dt_s;
    previous_geometric_m_[s] = lengths[s];
    tensions[s] = string_tension(unit.string, payout_m_[s], lengths[s], length_rate - payout_velocity_mps_[s]);
    // Motor: the string pulls the payout out, the motor force winds it in.
    const double v = payout_velocity_mps_[s];
    const double friction = unit.motor.coulomb_friction_n * std::clamp(v / 1e-3, -1.0, 1.0) +
                            unit.motor.viscous_friction_n_s_per_m * v;
    const double acceleration = (tensions[s] - diagnostics_.motor_forces_n[s] - friction) / mass;
    payout_velocity_mps_[s] += acceleration * dt_s;
    payout_m_[s] += payout_velocity_mps_[s] * dt_s;
  }
  const StringWrench wrench = string_wrench(geometry, hand_pose_, tensions);

  // Hand: impedance towards the reference, plus the strings.
  const HandTarget target = trajectory_->sample(t_s);
  const Eigen::Vector3d reference_velocity = (target.pose.position_m - previous_reference_pose_.position_m) / dt_s;
  const double reference_grasp_rate = (target.pose.grasp_radius_m - previous_reference_pose_.grasp_radius_m) / dt_s;
  previous_reference_pose_ = target.pose;
  const Eigen::Vector3d hand_force = hand.stiffness_n_per_m * (target.pose.position_m - hand_pose_.position_m) +
                                     hand.damping_n_s_per_m * (reference_velocity - hand_velocity_mps_) +
                                     target.push_force_n + wrench.force_n;
  hand_velocity_mps_ += hand_force / hand.mass_kg * dt_s;
  hand_pose_.position_m += hand_velocity_mps_ * dt_s;

  const Eigen::AngleAxisd rotation_error(target.pose.orientation * hand_pose_.orientation.conjugate());
  Eigen::Vector3d rotvec = rotation_error.angle() * rotation_error.axis();
  if (rotation_error.angle() > M_PI) rotvec = (rotation_error.angle() - 2.0 * M_PI) * rotation_error.axis();
  const Eigen::Vector3d torque = hand.rotational_stiffness_nm_per_rad * rotvec -
                                 hand.rotational_damping_nm_s_per_rad * hand_angular_velocity_ + wrench.moment_nm;
  hand_angular_velocity_ += torque / hand.rotational_inertia_kg_m2 * dt_s;
  const double angle = hand_angular_velocity_.norm() * dt_s;
  if (angle > 0.0) {
    hand_pose_.orientation =
        (Eigen::Quaterniond(Eigen::AngleAxisd(angle, hand_angular_velocity_.normalized())) * hand_pose_.orientation)
            .normalized();
  }

  const double grasp_force = hand.grasp_stiffness_n_per_m * (target.pose.grasp_radius_m - hand_pose_.grasp_radius_m) +
                             hand.grasp_damping_n_s_per_m * (reference_grasp_rate - grasp_rate_mps_) +
                             wrench.grasp_force_n;
  grasp_rate_mps_ += grasp_force / hand.grasp_mass_kg * dt_s;
  hand_pose_.grasp_radius_m += grasp_rate_mps_ * dt_s;
  // The exoskeleton's mechanical stops.
  if (hand_pose_.grasp_radius_m > geometry.grasp_radius_max_m) {
    hand_pose_.grasp_radius_m = geometry.grasp_radius_max_m;
    grasp_rate_mps_ = std::min(grasp_rate_mps_, 0.0);
  } else if (hand_pose_.grasp_radius_m < geometry.grasp_radius_min_m) {
    hand_pose_.grasp_radius_m = geometry.grasp_radius_min_m;
    grasp_rate_mps_ = std::max(grasp_rate_mps_, 0.0);
  }

  ++step_count_;
  diagnostics_.sim_time_s = static_cast<double>(step_count_) * dt_s;
  diagnostics_.hand_pose = hand_pose_;
  diagnostics_.hand_velocity_mps = hand_velocity_mps_;
  diagnostics_.reference = target;
  diagnostics_.felt = wrench;
  diagnostics_.true_tensions_n = tensions;
  diagnostics_.free_lengths_m = payout_m_;
  diagnostics_.geometric_lengths_m = lengths;
}

DriverStatus SimCableDriver::activate(std::int64_t) {
  if (!configured_) return DriverStatus::not_configured;
  setpoint_ = CableSetpoint{};
  setpoint_.tensions_n.fill(platform_.geometry.tension_min_n);
  setpoint_.lengths_m = diagnostics_.geometric_lengths_m;
  commanded_tensions_n_ = setpoint_.tensions_n;
  return DriverStatus::ok;
}

DriverStatus SimCableDriver::deactivate(std::int64_t now_ns) {
  if (!configured_) return DriverStatus::not_configured;
  CableSetpoint safe;
  safe.tensions_n.fill(platform_.geometry.tension_min_n);
  safe.lengths_m = diagnostics_.geometric_lengths_m;
  return write(now_ns, safe);
}

DriverStatus SimCableDriver::read(std::int64_t, CableReading& reading) {
  if (!configured_) return DriverStatus::not_configured;
  reading.stamp_ns = static_cast<std::int64_t>(std::llround(diagnostics_.sim_time_s * 1e9));
  reading.grasp_stop_force_n = diagnostics_.grasp_stop_force_n;
  reading.commanded_tensions_n = commanded_tensions_n_;
  const double ea = params_.unit.string.axial_stiffness_n;
  const double slack_n = 0.5 * platform_.geometry.tension_min_n;
  for (int s = 0; s < kStringCount; ++s) {
    reading.tensions_n[s] = measured_tensions_n_[s];
    const double stretch = params_.stretch_compensation ? 1.0 + std::max(0.0, measured_tensions_n_[s]) / ea : 1.0;
    reading.lengths_m[s] = encoder_lengths_m_[s] * stretch;
    UnitStatus status = UnitStatus::ok;
    if (force_sensor_saturated(params_.unit.force_sensor, sensor_readings_n_[s])) {
      status = UnitStatus::force_sensor_saturated;
    } else if (loop_->saturated()[s]) {
      status = UnitStatus::motor_force_saturated;
    } else if (measured_tensions_n_[s] < slack_n) {
      status = UnitStatus::string_slack;
    }
    reading.unit_status[s] = status;
  }
  return DriverStatus::ok;
}

DriverStatus SimCableDriver::write(std::int64_t, const CableSetpoint& setpoint) {
  if (!configured_) return DriverStatus::not_configured;
  DriverStatus status = DriverStatus::ok;
  if (all_finite(setpoint.tensions_n) && (setpoint.mode == ControlMode::hybrid || all_finite(setpoint.lengths_m))) {
    setpoint_ = setpoint;
  } else {
    status = DriverStatus::invalid_command;  // keep the previous setpoint
  }
  const double dt_s = 1.0 / params_.physics_rate_hz;
  for (int inner = 0; inner < inner_steps_per_cycle_; ++inner) {
    diagnostics_.motor_forces_n = loop_->update(measured_tensions_n_, encoder_lengths_m_, setpoint_);
    commanded_tensions_n_ = loop_->tension_setpoints_n();
    diagnostics_.grasp_stop_force_n = loop_->grasp_stop_force_n();
    diagnostics_.grasp_stop_radius_estimate_m = loop_->grasp_stop_radius_estimate_m();
    for (int sub = 0; sub < substeps_per_inner_; ++sub) physics_step(dt_s);
    sample_sensors();
  }
  return status;
}

}  // namespace hx::cable_gateway
