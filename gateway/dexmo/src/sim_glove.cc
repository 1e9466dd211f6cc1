#include "hx/dexmo_gateway/sim_glove.h"

#include "hx/core/config.h"
#include "hx/hand/dexmo_torque.h"

#include <algorithm>
#include <cmath>

namespace hx::dexmo_gateway {

namespace {

bool finite_command(const GloveCommand& command) {
  for (const FingerCommand& f : command.fingers) {
    if (!std::isfinite(f.target_bend) || !std::isfinite(f.stiffness)) return false;
  }
  return true;
}

}  // namespace

SimGloveConfig load_sim_glove_config(const ConfigNode& node) {
  node.expect_only_keys({"physics_step_us", "command_rate_hz", "sensor_bits", "sensor_noise", "seed",
                         "bar_range_deg", "inertia_kg_m2", "damping_nm_s_per_rad", "initial_bend", "abduction",
                         "thumb_cmc_flex", "user"});
  SimGloveConfig c;
  c.physics_step_ns = static_cast<std::int64_t>(node.get_in_range_or<int>("physics_step_us", 10, 100000, 1000)) * 1000;
  c.command_rate_hz = node.get_in_range_or<double>("command_rate_hz", 1.0, 1000.0, 100.0);
  c.sensor_bits = node.get_in_range_or<int>("sensor_bits", 4, 24, 12);
  c.sensor_noise = node.get_in_range_or<double>("sensor_noise", 0.0, 0.1, 0.0);
  c.seed = static_cast<unsigned>(node.get_in_range_or<int>("seed", 0, 1 << 30, 1));
  c.bar_range_rad = node.get_in_range_or<double>("bar_range_deg", 10.0, 180.0, 90.0) * M_PI / 180.0;
  c.inertia_kg_m2 = node.get_in_range_or<double>("inertia_kg_m2", 1e-7, 1.0, 2.0e-4);
  c.damping_nm_s_per_rad = node.get_in_range_or<double>("damping_nm_s_per_rad", 0.0, 10.0, 0.05);
  c.initial_bend = node.get_in_range_or<double>("initial_bend", 0.0, 1.0, 0.0);
  if (node.has("abduction")) {
    const std::vector<double> a = node.get_vector("abduction", kFingerCount);
    for (int f = 0; f < kFingerCount; ++f) {
      if (!(a[static_cast<std::size_t>(f)] >= 0.0 && a[static_cast<std::size_t>(f)] <= 1.0)) {
        node.child("abduction").fail("readings must be within [0, 1]");
      }
      c.abduction[static_cast<std::size_t>(f)] = a[static_cast<std::size_t>(f)];
    }
  }
  c.thumb_cmc_flex = node.get_in_range_or<double>("thumb_cmc_flex", 0.0, 1.0, 0.5);
  if (auto user = node.optional_child("user")) {
    user->expect_only_keys({"goal_bend", "max_torque_nm", "gain_nm_per_rad"});
    SimUserConfig u;
    u.goal_bend = user->get_in_range_or<double>("goal_bend", 0.0, 1.0, 1.0);
    u.max_torque_nm = user->get_in_range_or<double>("max_torque_nm", 0.0, 2.0, 0.15);
    u.gain_nm_per_rad = user->get_in_range_or<double>("gain_nm_per_rad", 0.0, 100.0, 0.5);
    c.user.fill(u);
  }
  return c;
}

ConfigureResult SimGlove::configure(const ConfigNode& section) {
  try {
    config_ = load_sim_glove_config(section);
  } catch (const std::exception& e) {
    return {false, e.what()};
  }
  command_period_ns_ = static_cast<std::int64_t>(std::llround(1e9 / config_.command_rate_hz));
  rng_.seed(config_.seed);
  started_ = false;
  return {true, ""};
}

DriverStatus SimGlove::deactivate(std::int64_t now_ns) {
  GloveCommand off;
  for (FingerCommand& f : off.fingers) f.stiffness = 0.0;
  return write(now_ns, off);  // a release takes effect at once
}

SimGlove::SimGlove(const SimGloveConfig& config)
    : config_(config),
      command_period_ns_(static_cast<std::int64_t>(std::llround(1e9 / config.command_rate_hz))),
      rng_(config.seed) {}

DriverStatus SimGlove::activate(std::int64_t now_ns) {
  time_ns_ = now_ns;
  next_command_tick_ns_ = now_ns;
  for (FingerState& s : state_) s = FingerState{config_.initial_bend, 0.0, 0.0};
  active_ = GloveCommand{};  // stiffness 0: command = state, no force
  for (int f = 0; f < kFingerCount; ++f) active_.fingers[static_cast<std::size_t>(f)].target_bend = config_.initial_bend;
  has_pending_ = false;
  started_ = true;
  return DriverStatus::ok;
}

double SimGlove::quantize(double normalised) {
  if (config_.sensor_noise > 0.0) normalised += config_.sensor_noise * noise_(rng_);
  const double levels = std::ldexp(1.0, config_.sensor_bits) - 1.0;
  return std::round(std::clamp(normalised, 0.0, 1.0) * levels) / levels;
}

DriverStatus SimGlove::read(std::int64_t now_ns, GloveReading& reading) {
  if (!started_) return DriverStatus::not_configured;
  advance_to(now_ns);
  reading.stamp_ns = time_ns_;
  for (int f = 0; f < kFingerCount; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    reading.bend[fs] = quantize(state_[fs].bend);
    reading.abduction[fs] = quantize(config_.abduction[fs]);
    reading.applied_target[fs] = active_.fingers[fs].target_bend;
    reading.applied_stiffness[fs] = active_.fingers[fs].enabled ? active_.fingers[fs].stiffness : 0.0;
  }
  reading.thumb_cmc_flex = quantize(config_.thumb_cmc_flex);
  return DriverStatus::ok;
}

DriverStatus SimGlove::write(std::int64_t now_ns, const GloveCommand& command) {
  if (!started_) return DriverStatus::not_configured;
  if (!finite_command(command)) return DriverStatus::invalid_command;
  advance_to(now_ns);
  ++counters_.commands_written;
  // A command that releases every finger (the gateway's safe state) takes
  // effect at once, like the device's torque-off: only force feedback waits
  // for the command slot (command_rate_hz).
  bool releases_all = true;
  for (const FingerCommand& f : command.fingers) releases_all = releases_all && (!f.enabled || f.stiffness <= 0.0);
  if (releases_all) {
    active_ = command;
    has_pending_ = false;
    return DriverStatus::ok;
  }
  if (has_pending_) ++counters_.commands_superseded;
  pending_ = command;
  has_pending_ = true;
  return DriverStatus::ok;
}

void SimGlove::advance_to(std::int64_t now_ns) {
  const double dt_s = static_cast<double>(config_.physics_step_ns) * 1e-9;
  while (time_ns_ + config_.physics_step_ns <= now_ns) {
    if (time_ns_ >= next_command_tick_ns_) {
      if (has_pending_) {
        active_ = pending_;
        has_pending_ = false;
        ++counters_.commands_latched;
      }
      next_command_tick_ns_ += command_period_ns_;
    }
    for (int f = 0; f < kFingerCount; ++f) step_finger(f, dt_s);
    time_ns_ += config_.physics_step_ns;
  }
  for (int f = 0; f < kFingerCount; ++f) {
    truth_.bend[static_cast<std::size_t>(f)] = state_[static_cast<std::size_t>(f)].bend;
    truth_.device_torque_nm[static_cast<std::size_t>(f)] = state_[static_cast<std::size_t>(f)].device_torque_nm;
  }
}

void SimGlove::step_finger(int f, double dt_s) {
  const auto fs = static_cast<std::size_t>(f);
  FingerState& s = state_[fs];
  const FingerCommand& command = active_.fingers[fs];
  const SimUserConfig& user = config_.user[fs];
  const double range = config_.bar_range_rad;
  const double goal = sim_input_.wearer_closing ? user.goal_bend : config_.initial_bend;
  const double tau_user =
      std::clamp(user.gain_nm_per_rad * (goal - s.bend) * range, -user.max_torque_nm, user.max_torque_nm);
  const double stiffness = std::clamp(command.stiffness, 0.0, hand::kMaxStiffness);
  const double tau_limit = command.enabled ? std::max(0.0, hand::holding_torque_nm(stiffness)) : 0.0;
  const double gamma = std::clamp(command.target_bend, 0.0, 1.0);
  const bool palmar = command.direction == ConstraintDirection::palmar;
  double tau_device = 0.0;
  if (tau_limit > 0.0) {
    if (palmar && s.bend >= gamma) tau_device = -tau_limit;
    if (!palmar && s.bend <= gamma) tau_device = tau_limit;
  }
  s.velocity_rad_s += (tau_user + tau_device - config_.damping_nm_s_per_rad * s.velocity_rad_s) /
                      config_.inertia_kg_m2 * dt_s;
  double next = s.bend + s.velocity_rad_s * dt_s / range;
  if (tau_limit > 0.0) {
    // The admittance loop holds γ: reaching γ while the user's torque does not
    // exceed τ(a) stops the finger; being pushed back stops at γ too.
    const double user_into_constraint = palmar ? tau_user : -tau_user;
    const bool crossing_in = palmar ? (s.bend <= gamma && next > gamma) : (s.bend >= gamma && next < gamma);
    const bool crossing_back = palmar ? (s.bend >= gamma && next < gamma) : (s.bend <= gamma && next > gamma);
    if ((crossing_in && user_into_constraint <= tau_limit) || crossing_back) {
      next = gamma;
      s.velocity_rad_s = 0.0;
    }
  }
  if (next <= 0.0 || next >= 1.0) {
    next = std::clamp(next, 0.0, 1.0);
    s.velocity_rad_s = 0.0;
  }
  s.bend = next;
  s.device_torque_nm = std::abs(tau_device);
}

}  // namespace hx::dexmo_gateway
