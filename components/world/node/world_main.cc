// hx_world — the one owner of the world's movable objects (docs/scene.md,
// "Movable objects"): Bullet rigid bodies against the static scene, stepped
// on its own clock at the platform's 1 kHz.
//
// Reads                                              Writes
//   hx/cable/{platform}/object_wrench  control_fast,    hx/world/objects       control_fast, every step (1 kHz)
//     one per effector estimate, per platform of      hx/world/last_state    latched, every 10th step
//     --platforms (the environment's reaction forces) hx/diagnostics/status  1 Hz
//   hx/world/last_state  latched, at start only (a restart resumes from it)
//
// Why periodic: the world is a simulation with a time of its own, as the
// simulated devices are; it moves (a box falls, slides to rest) whether or
// not any device answers. Each step applies every platform's newest object
// forces (held for force_hold_ms at most: an environment that stops
// pushes no more), steps once, and publishes every object's state.
//
// Restart: for resume_wait_ms after start the world only listens to
// hx/world/last_state; the last state a previous run published there
// (transient local, every 10 ms: at most 10 steps of motion are lost) is
// where it resumes, step count included. Heard nothing: the scene
// file's poses, at rest.
//
// --replay FILE (no DDS): a recording's hx/world/objects re-stepped from the
// scene file with the forces each step applied, compared with the recorded
// states (hx/world/world_replay.h says why this, and not a DDS replay of the
// forces); exit 0 when every pose is within --tolerance-m, 1 when not.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <deque>
#include <optional>
#include <mutex>
#include <string>
#include <vector>

#include "hx/core/component.h"
#include "hx/core/config_path.h"
#include "hx/core/msg_eigen.h"
#include "hx/scene/scene_model.h"
#include "hx/scene/served_devices.h"
#include "hx/world/resume_file.h"
#include "hx/world/world_config.h"
#include "hx/world/world_dynamics.h"
#include "hx/world/world_replay.h"

namespace {

class WorldNode final : public hx::Component {
 public:
  struct Options {
    std::string config_file = hx::default_config_path("world/world.yaml");
    std::string scene_file;
    std::string platforms{hx::DeviceNames::kDefaultPlatform};
    std::string replay_file;
    double tolerance_m = 1e-9;
  };
  struct Config {
    hx::world::WorldConfig world;
    hx::scene::SceneModel scene;
    std::vector<std::string> platforms;
  };
  static void add_options(hx::CommandLine& app, Options& o) {
    app.add_option("--config", o.config_file, "World configuration (YAML)")->capture_default_str();
    app.add_option("--scene", o.scene_file, "Scene file (replaces the configuration's scene)");
    app.add_option("--platforms", o.platforms,
                   "The platforms whose object forces act on the world, NAME[,NAME...]: hx/cable/NAME/object_wrench")
        ->capture_default_str();
    app.add_option("--replay", o.replay_file,
                   "No DDS: re-step this recording's hx/world/objects from the scene file with the forces each step "
                   "applied, compare the poses with the recorded ones and exit (0: all within --tolerance-m)");
    app.add_option("--tolerance-m", o.tolerance_m, "--replay: the largest position error that counts as a match")
        ->capture_default_str()
        ->range(0.0, 1.0);
  }
  /// --replay: the deterministic replay (hx/world/world_replay.h); prints its figures.
  static std::optional<int> run_offline(const Options& o, const Config& c) {
    if (o.replay_file.empty()) return std::nullopt;
    try {
      const hx::world::ReplayFigures f = hx::world::replay_recording(o.replay_file, c.scene, c.world.dynamics);
      std::printf("hx_world --replay %s (scene %s):\n  %zu recorded steps (%lld to %lld); %lld stepped before the "
                  "recording began, with no force; %zu compared, %zu re-synced after a gap\n",
                  o.replay_file.c_str(), c.world.scene_file.c_str(), f.recorded,
                  static_cast<long long>(f.first_step), static_cast<long long>(f.last_step),
                  static_cast<long long>(f.stepped_before), f.compared, f.resyncs);
      std::printf("  largest errors: position %.3g m (object '%s', step %lld), orientation %.3g rad, velocity %.3g "
                  "m/s\n",
                  f.max_position_error_m, f.worst_object.c_str(), static_cast<long long>(f.worst_step),
                  f.max_orientation_error_rad, f.max_velocity_error_mps);
      const bool match = f.compared > 0 && f.max_position_error_m <= o.tolerance_m;
      std::printf("  %s: every pose within %.3g m%s\n", match ? "match" : "MISMATCH", o.tolerance_m,
                  match ? (f.resyncs == 0 && f.max_position_error_m == 0.0
                               ? " (bit-identical: the engine is deterministic for the same inputs)"
                               : "")
                        : " is not true");
      return match ? 0 : 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hx_world: %s\n", e.what());
      return 2;
    }
  }
  static Config configure(const Options& o, hx::NodeOptions& node) {
    Config c;
    c.world = hx::world::load_world_config(o.config_file, o.scene_file);
    c.scene = hx::scene::load_scene(c.world.scene_file);
    c.platforms = hx::scene::parse_device_list("--platforms", o.platforms);
    node.rate_hz = 1.0 / c.world.dynamics.step_s;
    return c;
  }

  WorldNode(hx::NodeRuntime& node, const Config& config)
      : Component(node),
        config_(config.world),
        world_(config.scene, config.world.dynamics),
        objects_out_(output(hx::topics::kWorldObjects)),
        last_state_out_(output(hx::topics::kWorldLastState)),
        forces_applied_(node.counter("forces_applied")),
        forces_rejected_(node.counter("forces_rejected")),
        resumed_step_(node.gauge("resumed_step")),
        step_work_(node.histogram("step_work")) {
    hx::InputOptions passive;
    passive.passive = true;
    passive.one_writer = false;
    previous_run_ = &input(hx::topics::kWorldLastState, [](const hx::WorldObjects&, const hx::Received&) {}, passive);
    for (const std::string& name : config.platforms) {
      platforms_.emplace_back();
      Platform& p = platforms_.back();
      p.devices.platform = name;
      hx::InputOptions options;
      options.devices = &p.devices;
      input(hx::topics::kObjectWrench, [this, &p](const hx::ObjectWrench& w, const hx::Received&) { on_wrench(p, w); },
            options);
    }
    sample_.objects().resize(world_.object_count());
    for (std::size_t i = 0; i < world_.object_count(); ++i) {
      sample_.objects()[i].name(world_.object(i).name);
      sample_.objects()[i].shape(world_.object(i).shape == hx::scene::MovableShape::cylinder ? hx::WORLD_SHAPE_CYLINDER
                                                                                          : hx::WORLD_SHAPE_BOX);
      hx::to_msg(world_.object(i).box_size_m, sample_.objects()[i].size_m());
    }
    sample_.step_s(config_.dynamics.step_s);
    snapshot_.names.resize(world_.object_count());
    snapshot_.states.resize(world_.object_count());
    for (std::size_t i = 0; i < world_.object_count(); ++i) snapshot_.names[i] = world_.object(i).name;
    if (!config_.resume_file.empty()) {
      hx::Strand& disk = add_strand();
      snapshot_timer_ = &timer([this](int64_t now_ns) { write_snapshot(now_ns); }, &disk);
      snapshot_timer_->arm(hx::monotonic_ns() + kSnapshotPeriodNs);
    }
    spdlog::info("world: {} movable objects, {} static colliders, step {} ms", world_.object_count(),
                 world_.static_collider_count(), 1e3 * config_.dynamics.step_s);
  }

  bool periodic() const override { return true; }

  void cycle(int64_t now_ns) override {
    with(default_strand(), [&] {
      if (start_ns_ == 0) start_ns_ = now_ns;
      if (!started_) {
        if (now_ns - start_ns_ < static_cast<int64_t>(config_.resume_wait_s * 1e9)) return;
        resume();
        started_ = true;
      }
      apply_forces(now_ns);
      record_applied();
      const int64_t before = hx::monotonic_ns();
      world_.step();
      step_work_.record(hx::monotonic_ns() - before);
      publish();
    });
  }

 private:
  struct Platform {
    hx::DeviceNames devices;
    hx::ObjectWrench newest;
    int64_t received_ns = 0;  // monotonic; 0: none yet
  };

  void on_wrench(Platform& p, const hx::ObjectWrench& w) {
    p.newest = w;
    p.received_ns = hx::monotonic_ns();
  }

  /// Every platform's newest forces, while they are fresh.
  void apply_forces(int64_t now_ns) {
    const auto hold_ns = static_cast<int64_t>(config_.force_hold_s * 1e9);
    for (const Platform& p : platforms_) {
      if (p.received_ns == 0 || now_ns - p.received_ns > hold_ns) continue;
      for (const hx::ObjectForce& f : p.newest.forces()) {
        const bool ok = world_.apply_force(f.object_index(), hx::to_eigen(f.force_n()), hx::to_eigen(f.point_m()));
        (ok ? forces_applied_ : forces_rejected_).increment();
      }
    }
  }

  /// The last state of a previous run, when its objects are these: a live
  /// hx/world/last_state, else the resume file.
  void resume() {
    hx::WorldObjects last;
    if (!previous_run_->take_newest(last)) {
      if (resume_from_file()) return;
      spdlog::info("world: no previous state heard in {} ms; starting from the scene file", 1e3 * config_.resume_wait_s);
      return;
    }
    if (last.objects().size() != world_.object_count()) {
      spdlog::warn("world: the last published state has {} objects, the scene {}; starting from the scene file",
                   last.objects().size(), world_.object_count());
      return;
    }
    for (std::size_t i = 0; i < world_.object_count(); ++i) {
      const hx::WorldObject& o = last.objects()[i];
      if (o.name() != world_.object(i).name) {
        spdlog::warn("world: the last published state names '{}' where the scene has '{}'; starting from the scene file",
                     o.name(), world_.object(i).name);
        return;
      }
    }
    for (std::size_t i = 0; i < world_.object_count(); ++i) {
      const hx::WorldObject& o = last.objects()[i];
      hx::world::ObjectState s;
      s.position_m = hx::to_eigen(o.world_from_object().position());
      s.orientation = hx::to_eigen(o.world_from_object().orientation());
      s.linear_velocity_mps = hx::to_eigen(o.linear_velocity());
      s.angular_velocity_radps = hx::to_eigen(o.angular_velocity());
      if (!world_.set_state(i, s)) spdlog::warn("world: the last state of '{}' is not usable; kept the file's", o.name());
    }
    world_.restore_step_count(static_cast<int64_t>(last.step()));
    resumed_step_.set(static_cast<double>(last.step()));
    spdlog::info("world: resumed from step {} of the last published state", last.step());
  }

  bool resume_from_file() {
    if (config_.resume_file.empty()) return false;
    hx::world::WorldSnapshot file;
    bool found = false;
    const std::string error = hx::world::read_resume_file(config_.resume_file, file, found);
    if (!found) return false;
    if (!error.empty() || file.names != snapshot_.names) {
      spdlog::warn("world: {} is not this scene's state ({}); starting from the scene file", config_.resume_file,
                   error.empty() ? "other objects" : error);
      return false;
    }
    for (std::size_t i = 0; i < file.states.size(); ++i)
      if (!world_.set_state(i, file.states[i])) spdlog::warn("world: the state of '{}' in {} is not usable", file.names[i], config_.resume_file);
    world_.restore_step_count(file.step);
    resumed_step_.set(static_cast<double>(file.step));
    spdlog::info("world: resumed from step {} of {} (the last state published)", file.step, config_.resume_file);
    return true;
  }

  /// The timer on its own strand: the newest snapshot to disk.
  void write_snapshot(int64_t now_ns) {
    snapshot_timer_->arm(now_ns + kSnapshotPeriodNs);
    {
      std::lock_guard<std::mutex> lock(snapshot_mutex_);
      if (!snapshot_fresh_) return;
      disk_copy_ = snapshot_;
      snapshot_fresh_ = false;
    }
    if (!hx::world::write_resume_file(config_.resume_file, disk_copy_) && !write_failed_) {
      write_failed_ = true;
      spdlog::warn("world: cannot write {}", config_.resume_file);
    }
  }

  /// Hands the state just published to the disk timer, never waiting for it.
  void offer_snapshot() {
    std::unique_lock<std::mutex> lock(snapshot_mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return;
    snapshot_.step = world_.step_count();
    for (std::size_t i = 0; i < world_.object_count(); ++i) snapshot_.states[i] = world_.state(i);
    snapshot_fresh_ = true;
  }

  /// What acts on each object in this step, published with its result.
  void record_applied() {
    for (std::size_t i = 0; i < world_.object_count(); ++i) {
      Eigen::Vector3d force, torque;
      world_.applied(i, force, torque);
      hx::to_msg(force, sample_.objects()[i].applied_force_n());
      hx::to_msg(torque, sample_.objects()[i].applied_torque_nm());
    }
  }

  void publish() {
    sample_.step(static_cast<uint64_t>(world_.step_count()));
    for (std::size_t i = 0; i < world_.object_count(); ++i) {
      const hx::world::ObjectState s = world_.state(i);
      hx::WorldObject& o = sample_.objects()[i];
      hx::to_msg(s.position_m, o.world_from_object().position());
      hx::to_msg(s.orientation, o.world_from_object().orientation());
      hx::to_msg(s.linear_velocity_mps, o.linear_velocity());
      hx::to_msg(s.angular_velocity_radps, o.angular_velocity());
    }
    objects_out_.write(sample_);
    if (world_.step_count() % kLastStateEverySteps == 0) {
      last_state_out_.write(sample_);
      if (snapshot_timer_) offer_snapshot();
    }
  }

  static constexpr int64_t kLastStateEverySteps = 10;
  static constexpr int64_t kSnapshotPeriodNs = 10'000'000;

  const hx::world::WorldConfig config_;
  hx::world::WorldDynamics world_;
  hx::Output<hx::WorldObjectsPubSubType>& objects_out_;
  hx::Output<hx::WorldObjectsPubSubType>& last_state_out_;
  hx::Input<hx::WorldObjectsPubSubType>* previous_run_ = nullptr;
  std::deque<Platform> platforms_;  // stable addresses: the handlers hold them
  hx::Counter &forces_applied_, &forces_rejected_;
  hx::Gauge& resumed_step_;
  hx::DurationHistogram& step_work_;  // the engine's step alone (world_bench times it without DDS)
  hx::WorldObjects sample_;
  int64_t start_ns_ = 0;
  bool started_ = false;
  // The resume file: the loop's copy (snapshot_, under snapshot_mutex_) and the timer's.
  hx::Timer* snapshot_timer_ = nullptr;
  std::mutex snapshot_mutex_;
  hx::world::WorldSnapshot snapshot_, disk_copy_;
  bool snapshot_fresh_ = false;
  bool write_failed_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  return hx::run_component<WorldNode>(
      argc, argv,
      {"world",
       "hx_world: the movable objects' dynamics (Bullet), stepped at 1 kHz, published on hx/world/objects;\n"
       "each platform's hx/cable/NAME/object_wrench acts on them.",
       1000.0, hx::kControlPriority});  // its platforms: --platforms (a list)
}
