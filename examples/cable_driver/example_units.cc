// example_units: a cable driver plugin for a lab's own 8 actuating units, as
// docs/drivers.md tells it. Build it out of tree against an installed hx:
//
//   cmake -S examples/cable_driver -B build-driver && cmake --build build-driver
//   # gateway file:  gateway: {driver: {plugin: /path/to/libexample_units.so, watchdog_ms: 20}}
//   hx_cable_gateway --config my_gateway.yaml
//
// The shape every hardware driver takes:
//   - the link to the units' controllers (a serial line, UDP) lives in a
//     thread of the driver (UnitLink), which runs at the units' rate, blocks
//     on its I/O as it must, and owns every system call;
//   - read() and write() only hand a value to that thread or take one from
//     it through a lock-free mailbox (Latest<T>): they never block,
//     allocate, log or lock, so the gateway's 1 kHz cycle never waits for
//     the wire;
//   - the units keep their own watchdog: without a new setpoint for
//     watchdog_ms they go to Tmin by themselves, whatever the gateway does
//     (a gateway that died, a cable pulled out). The gateway's safe state
//     (ramp to Tmin when its commands stop; deactivate() before it exits) is
//     the first line, the device's watchdog the last.
//
// Here the "controllers" are a model run by the link thread itself (each
// unit a tension servo with a first-order lag; the user's hand a mass held
// by an arm's impedance, moved by the strings' force, its orientation and
// grip held by the user), so that the example drives the platform loop
// (tension solver, demo environment) with no hardware. With real units,
// UnitLink::exchange() writes the setpoint frame to the port and parses
// the answer.
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "hx/cable_gateway/driver_plugin.h"
#include "hx/cable_gateway/string_wrench.h"
#include "hx/tension/geometry.h"

namespace {

namespace gw = hx::cable_gateway;
namespace tension = hx::tension;

/// The newest value of T from one thread to another: a triple buffer,
/// wait-free on both sides (one writer thread, one reader thread).
template <class T>
class Latest {
 public:
  /// Writer: publishes `value` (the reader takes the newest one).
  void put(const T& value) {
    slots_[back_] = value;
    back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & kIndex;
  }
  /// Reader: the newest value into `out`; false when none came since the last take.
  bool take(T& out) {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndex;
    out = slots_[front_];
    return true;
  }

 private:
  static constexpr unsigned kIndex = 3, kFresh = 4;
  T slots_[3]{};
  std::atomic<unsigned> middle_{1};
  unsigned back_ = 0;   // the writer's
  unsigned front_ = 2;  // the reader's
};

struct LinkParams {
  std::chrono::microseconds period{1000};  // the units' exchange rate
  double watchdog_s = 0.02;                // the units' own: no setpoint for this long -> Tmin
  double time_constant_s = 0.003;          // each unit's tension servo
  // The user's arm (the model only): mass, stiffness, damping, and a slow circle it follows.
  double hand_mass_kg = 1.0, arm_stiffness_n_per_m = 400.0, arm_damping_n_s_per_m = 40.0;
  Eigen::Vector3d rest_m{0.0, 0.0, 0.06};
  double circle_radius_m = 0.02, circle_hz = 0.25;
};

/// What the units report each exchange.
struct UnitFrame {
  gw::StringArray lengths_m{}, tensions_n{}, commanded_n{};
  bool link_ok = false;
  bool watchdog_tripped = false;
};

/// The link to the units' controllers: its own thread, at the units' rate.
class UnitLink {
 public:
  UnitLink(const gw::Platform& platform, const LinkParams& params) : platform_(platform), params_(params) {
    pose_.position_m = params.rest_m;
    pose_.grasp_radius_m = 0.5 * (platform.geometry.grasp_radius_min_m + platform.geometry.grasp_radius_max_m);
    tensions_.fill(platform.geometry.tension_min_n);
    commanded_ = tensions_;
    thread_ = std::thread([this] { run(); });
  }
  ~UnitLink() {
    stop_.store(true);
    thread_.join();
  }
  UnitLink(const UnitLink&) = delete;
  UnitLink& operator=(const UnitLink&) = delete;

  Latest<gw::StringArray> setpoints;  // write() -> the link
  Latest<UnitFrame> frames;           // the link -> read()

 private:
  void run() {
    auto next = std::chrono::steady_clock::now();
    double since_setpoint_s = 0.0, t_s = 0.0;
    const double dt_s = std::chrono::duration<double>(params_.period).count();
    while (!stop_.load(std::memory_order_relaxed)) {
      gw::StringArray setpoint;
      if (setpoints.take(setpoint)) {
        commanded_ = setpoint;
        since_setpoint_s = 0.0;
      } else {
        since_setpoint_s += dt_s;
      }
      const bool tripped = since_setpoint_s > params_.watchdog_s;
      if (tripped) commanded_.fill(platform_.geometry.tension_min_n);
      exchange(t_s, dt_s);
      UnitFrame frame;
      frame.lengths_m = tension::string_lengths(platform_.geometry, pose_);
      frame.tensions_n = tensions_;
      frame.commanded_n = commanded_;
      frame.link_ok = true;
      frame.watchdog_tripped = tripped;
      frames.put(frame);
      t_s += dt_s;
      next += params_.period;
      std::this_thread::sleep_until(next);
    }
  }
  /// One exchange with the units (here: their model over one period).
  void exchange(double t_s, double dt_s) {
    constexpr int kSubsteps = 10;
    const double h = dt_s / kSubsteps;
    const double w = 2.0 * M_PI * params_.circle_hz;
    for (int k = 0; k < kSubsteps; ++k) {
      for (int i = 0; i < gw::kStringCount; ++i) {
        const auto s = static_cast<std::size_t>(i);
        tensions_[s] += (commanded_[s] - tensions_[s]) * h / params_.time_constant_s;
      }
      const double t = t_s + k * h;
      const Eigen::Vector3d reference =
          params_.rest_m + params_.circle_radius_m * Eigen::Vector3d(std::cos(w * t) - 1.0, std::sin(w * t), 0.0);
      const Eigen::Vector3d strings = gw::string_wrench(platform_.geometry, pose_, tensions_).force_n;
      const Eigen::Vector3d force = params_.arm_stiffness_n_per_m * (reference - pose_.position_m) -
                                    params_.arm_damping_n_s_per_m * velocity_ + strings;
      velocity_ += force / params_.hand_mass_kg * h;
      pose_.position_m += velocity_ * h;
    }
  }

  const gw::Platform& platform_;
  const LinkParams params_;
  // The link thread's.
  tension::EffectorPose pose_;
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  gw::StringArray tensions_{}, commanded_{};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class ExampleUnits final : public gw::CableDriver {
 public:
  explicit ExampleUnits(gw::CableDriverContext& context) : platform_(*context.platform) {}

  /// Validates the section (the gateway file's driver: mapping) and opens the link.
  hx::ConfigureResult configure(const hx::ConfigNode& section) override {
    try {
      section.expect_only_keys({"plugin", "link_period_us", "watchdog_ms", "unit_time_constant_ms"});
      LinkParams params;
      params.period = std::chrono::microseconds(section.get_in_range_or<int>("link_period_us", 100, 10000, 1000));
      params.watchdog_s = section.get_in_range_or<double>("watchdog_ms", 1.0, 1000.0, 20.0) * 1e-3;
      params.time_constant_s = section.get_in_range_or<double>("unit_time_constant_ms", 0.1, 100.0, 3.0) * 1e-3;
      link_ = std::make_unique<UnitLink>(platform_, params);
    } catch (const std::exception& e) {
      return {false, e.what()};
    }
    return {true, ""};
  }
  /// Command = state: every unit at Tmin, and the first frame back (the
  /// only call that may wait: the gateway is not cycling yet).
  hx::DriverStatus activate(std::int64_t) override {
    if (!link_) return hx::DriverStatus::not_configured;
    gw::StringArray tmin;
    tmin.fill(platform_.geometry.tension_min_n);
    link_->setpoints.put(tmin);
    for (int waited_ms = 0; waited_ms < 500; ++waited_ms) {
      if (link_->frames.take(frame_)) return hx::DriverStatus::ok;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return hx::DriverStatus::hardware_error;  // the units never answered
  }
  /// The newest frame (the last one again when none came this cycle).
  hx::DriverStatus read(std::int64_t now_ns, gw::CableReading& reading) override {
    if (!link_) return hx::DriverStatus::not_configured;
    link_->frames.take(frame_);
    reading.stamp_ns = now_ns;
    reading.lengths_m = frame_.lengths_m;
    reading.tensions_n = frame_.tensions_n;
    reading.commanded_tensions_n = frame_.commanded_n;
    for (int i = 0; i < gw::kStringCount; ++i) {
      const auto s = static_cast<std::size_t>(i);
      reading.unit_status[s] = frame_.tensions_n[s] < 0.5 * platform_.geometry.tension_min_n
                                   ? gw::UnitStatus::string_slack
                                   : gw::UnitStatus::ok;
    }
    reading.grasp_stop_force_n = 0.0;  // these units render no grasp stop of their own
    return frame_.link_ok ? hx::DriverStatus::ok : hx::DriverStatus::hardware_error;
  }
  /// Hands the guarded tensions to the link (tension control only: a
  /// position_only setpoint is applied as its tensions).
  hx::DriverStatus write(std::int64_t, const gw::CableSetpoint& setpoint) override {
    if (!link_) return hx::DriverStatus::not_configured;
    link_->setpoints.put(setpoint.tensions_n);
    return hx::DriverStatus::ok;
  }
  /// Every string to Tmin; the link keeps sending it until the driver is destroyed.
  hx::DriverStatus deactivate(std::int64_t) override {
    if (!link_) return hx::DriverStatus::ok;
    gw::StringArray tmin;
    tmin.fill(platform_.geometry.tension_min_n);
    link_->setpoints.put(tmin);
    return hx::DriverStatus::ok;
  }

 private:
  const gw::Platform platform_;
  std::unique_ptr<UnitLink> link_;
  UnitFrame frame_;  // the cycle's
};

}  // namespace

HX_CABLE_DRIVER_PLUGIN(ExampleUnits, "example_units")
