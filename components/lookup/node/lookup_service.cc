// hx_lookup_service — the glove loop's inverse-mapping service (seed 000,
// sections VI–VIII): builds the lookup tables from the hand model, places the
// curves from the glove state and the hand pose, and turns the scene's curve
// hits into finger targets and stiffness.
//
// The hand pose (docs/frames.md): world_from_palm = world_from_platform *
// platform_from_effector * effector_from_palm, the static two from
// hx/frames/static (hx_frames), the moving one the newest hx/cable/{platform}/effector.
// pose_prediction_ms > 0: platform_from_effector is first carried forward
// with the estimate's linear and angular velocity from its stamp to the
// glove state's stamp plus pose_prediction_ms (when the command the frame
// gives is in effect at the glove: docs/frames.md). A resting hand is placed
// by the mean of its estimates since it came to rest (pose_rest_band_mm /
// _mrad, pose_rest_window_ms: lookup::PoseRestFilter), so the fingers it
// stops on a surface do not follow the estimate's count flips.
//
// Reads
//   hx/glove/{glove}/state        GloveState   control_slow  the glove's rate (gateway loop_rate_hz;
//                                                    sim: 100 Hz): each state places frames
//   hx/cable/{platform}/effector     EffectorState control_fast (passive, 1 kHz: the newest is read
//                                                    per frame; without a valid one, or
//                                                    without the frames below, for
//                                                    pose_timeout_ms: fixed_hand_pose)
//   hx/frames/static      FrameTransforms latched    world_from_platform, effector_from_palm
//   hx/scene/{glove}/curve_hits   CurveHits    control_slow  one per frame, echoes frame_seq
// Writes
//   hx/lookup/{glove}/tables      LookupTables latched       at start-up, again when a new reader matches
//   hx/lookup/{glove}/frames      CurveFrames  control_slow  one per glove state (at most command_rate_hz
//                                                    where a lab sets that limit)
//   hx/glove/{glove}/command      GloveCommand control_slow  one per frame, carrying the
//                                                    frame_seq / frame_stamp_ns it answers
//   hx/lookup/{glove}/grasp       GloveGrasp   control_slow  one per glove state: the moving objects the
//                                                    fingers are stopped on, the one held (lookup/grasp.h)
//   hx/diagnostics/status ComponentStatus 1 Hz: latency_p50_us / latency_p99_us
//                         (frame stamp → command), curve_hits_per_s, finger_hits_per_s,
//                         engaged_fingers, unanswered_frames, pose_from_platform,
//                         pose_rejected (estimates with a non-finite pose or velocity),
//                         pose_averaged (estimates in the resting hand's mean, 1 moving),
//                         pose_rest_restarts (estimates outside the band that started it again),
//                         pose_age_p50_us / pose_age_p99_us (the placing estimate's
//                         stamp → its frame's hits back), held_object (-1: none)
//
// Driven by its inputs, with no poll in between: a glove state places the
// curves and publishes the frames, so the lookup follows the glove's own
// rate and a command is held for one device period (docs/frames.md); a lab
// may still limit it with command_rate_hz (a rate limit on a schedule:
// hx/lookup/frame_loop.h; the paper's 30 Hz). The scene's hits that echo a frame
// give the command at once (intersection: γ from the hit segment/fraction;
// god object: γ from the closest curve point to CurveHit.proxy_point, in
// contact while the proxy is held back from the frame's fingertip by more
// than 0.1 mm). Stiffness is the hit's CurveHit.stiffness (the scene's
// material table). Watchdogs: no hits for a frame (nor a later one) within
// answer_timeout_ms of it (16.7 ms by default; each frame its own deadline,
// even when the next comes sooner) → a command with stiffness 0 answering
// it (counted unanswered_frames); no hand pose for pose_timeout_ms →
// fixed_hand_pose. Hits older than max_answer_age_frames are not used.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "hx/core/component.h"
#include "hx/core/config_path.h"
#include "hx/core/frame_messages.h"
#include "hx/core/msg_eigen.h"
#include "hx/hand/forward_kinematics.h"
#include "hx/lookup/frame_loop.h"
#include "hx/lookup/grasp.h"
#include "hx/lookup/inverse_mapping.h"
#include "hx/lookup/service_config.h"
#include "hx/hand/curve_hit_messages.h"
#include "lookup_messages.h"

namespace {

using hx::lookup::PublishedFrame;
namespace hand = hx::hand;
namespace lookup = hx::lookup;
constexpr int kFingers = hand::kFingerCount;

using lookup::ServiceConfig;

class LookupService final : public hx::Component {
 public:
  struct Options {
    std::string config_path = hx::default_config_path("glove/lookup.yaml");
    std::string mode;
    bool every_state = false;
    double answer_timeout_ms = 0.0;  // 0: the config's
    bool platform_pose = false;
    std::string side;  // empty: the config's
  };
  struct Config {
    ServiceConfig service;
    hand::HandModel model;
    std::string config_path;
  };
  static void add_options(hx::CommandLine& app, Options& o) {
    app.add_option("--config", o.config_path, "Lookup service YAML (samples, mode, hand_model, fixed_hand_pose, ...)")
        ->capture_default_str();
    app.add_option("--mode", o.mode, "Override the config's mode")->is_member({"intersection", "god_object"});
    app.add_flag("--every-state", o.every_state,
                 "Place frames for every glove state even where the config sets a command_rate_hz limit (under hx "
                 "replay --lockstep, where the recording chose the states)");
    app.add_option("--answer-timeout-ms", o.answer_timeout_ms,
                   "Override the config's answer_timeout_ms (no hits for a frame this long: a safe command)")
        ->range(1.0, 100000.0);
    app.add_flag("--platform-pose", o.platform_pose,
                 "Place the hand with the platform's effector pose even where the config says use_platform_pose: false "
                 "(the glove worn on the platform: config/deploy/glove_on_platform.yaml)");
    app.add_option("--side", o.side,
                   "The glove's hand, overriding the config's side: left loads the hand model mirrored "
                   "(hx::hand::mirrored; a lab file's glove side, docs/deployment.md)")
        ->is_member({"right", "left"});
  }
  static Config configure(const Options& o, hx::NodeOptions& node) {
    ServiceConfig config = lookup::load_service_config(o.config_path);
    if (o.mode == "intersection") config.lookup.inverse.mode = lookup::GoalMode::intersection;
    if (o.mode == "god_object") config.lookup.inverse.mode = lookup::GoalMode::god_object;
    config.every_state = o.every_state;
    if (o.answer_timeout_ms > 0) config.answer_timeout_ns = static_cast<int64_t>(o.answer_timeout_ms * 1e6);
    if (o.platform_pose) config.use_platform_pose = true;
    if (!o.side.empty()) config.side = o.side == "left" ? hand::Side::left : hand::Side::right;
    node.rate_hz = config.command_rate_hz;  // shown as the target rate; not a loop
    return Config{config, lookup::load_service_hand_model(config), o.config_path};
  }

  LookupService(hx::NodeRuntime& node, const Config& config)
      : Component(node),
        config_(config.service),
        model_(config.model),
        schedule_(config.service.command_rate_hz),
        tables_out_(output(hx::topics::kLookupTables)),
        frames_out_(output(hx::topics::kCurveFrames)),
        command_out_(output(hx::topics::kGloveCommand)),
        grasp_out_(output(hx::topics::kGloveGrasp)),
        answer_timer_(timer([this](int64_t) { on_unanswered(); })),
        pose_watchdog_(watchdog("pose", config.service.pose_timeout_ns, [this](int64_t) {
          pose_from_platform_ = false;
          rest_filter_.reset();
        })),
        rest_filter_(config.service.rest_band_m, config.service.rest_band_rad,
                     static_cast<int64_t>(std::llround(config.service.rest_window_s * 1e9))),
        latency_(node.histogram("latency")),
        pose_age_(node.histogram("pose_age")),
        hits_rate_metric_(node.gauge("curve_hits_per_s")),
        finger_hits_metric_(node.gauge("finger_hits_per_s")),
        engaged_metric_(node.gauge("engaged_fingers")),
        unanswered_metric_(node.counter("unanswered_frames")),
        pose_metric_(node.gauge("pose_from_platform")),
        pose_rejected_metric_(node.counter("pose_rejected")),
        pose_averaged_metric_(node.gauge("pose_averaged")),
        pose_restarts_metric_(node.counter("pose_rest_restarts")),
        held_metric_(node.gauge("held_object")),
        grasp_(config.service.grasp),
        data_(model_) {
    spdlog::info("lookup service: mode {}, hand {} ({}), config {}",
                 config_.lookup.inverse.mode == lookup::GoalMode::intersection ? "intersection" : "god_object",
                 config_.side == hand::Side::right ? "right" : "left", config_.hand_model_path, config.config_path);
    publish_tables();
    hx::InputOptions trigger;
    trigger.counts_as_cycle = true;
    input(hx::topics::kGloveState, [this](const hx::GloveState& s, const hx::Received& r) { on_state(s, r); }, trigger);
    hx::InputOptions passive;  // 1 kHz, read by the frames (one per glove state): no wake-up per pose
    passive.passive = true;
    effector_in_ = &input(hx::topics::kCableEffector, [](const hx::EffectorState&, const hx::Received&) {}, passive);
    hx::InputOptions latched;
    latched.newest_only = true;
    input(hx::topics::kFramesStatic, [this](const hx::FrameTransforms& t, const hx::Received&) { on_frame_tree(t); },
          latched);
    input(hx::topics::kCurveHits, [this](const hx::CurveHits& h, const hx::Received& r) { on_hits(h, r); });
  }

 private:
  /// The tables (latched). The model is fixed for the process; a new model
  /// means a restart, and rebuild_if_changed() keeps the version honest.
  void publish_tables() {
    lookup::rebuild_if_changed(model_, config_.lookup.lookup, tables_);
    std::array<Eigen::Isometry3d, kFingers> palm_from_curve;
    place_curves(model_, Eigen::Isometry3d::Identity(), hand::GloveParameters{}, palm_from_curve);
    hand::HandData grasp(model_);
    hand::GloveParameters closed;
    closed.bend.fill(1.0);
    hand::forward_kinematics(model_, Eigen::Isometry3d::Identity(), closed, grasp);
    std::array<double, kFingers> radius{};
    for (int f = 0; f < kFingers; ++f) radius[static_cast<std::size_t>(f)] = hand::power_grasp_radius_m(model_, grasp, f);
    lookup::to_message(tables_, palm_from_curve, radius, tables_message_);
    tables_out_.write(tables_message_);
    spdlog::info("published {}: version {:016x}, {} samples per finger", hx::topics::kLookupTables.of(devices()),
                 tables_.version, tables_.options.samples);
  }

  /// The lab's static transforms (latched, on change: may allocate and log).
  /// A glove on no platform (use_platform_pose: false) is placed by
  /// fixed_hand_pose and needs none: its frame tree need not have a palm_<glove>.
  void on_frame_tree(const hx::FrameTransforms& message) {
    if (!config_.use_platform_pose) return;
    try {
      const hx::FrameTree tree = hx::from_message(message);
      platform_frames_ = PlatformFrames{tree.get(hx::frames::kWorld, hx::frames::platform(devices())),
                                        tree.get(hx::frames::effector(devices()), hx::frames::palm(devices()))};
      const Eigen::Vector3d p = platform_frames_->world_from_platform.translation();
      const Eigen::Vector3d m = platform_frames_->effector_from_palm.translation();
      spdlog::info("frames from {}: world_from_platform [{:.4f}, {:.4f}, {:.4f}] m, effector_from_palm "
                   "[{:.4f}, {:.4f}, {:.4f}] m",
                   message.header().source().to_string(), p.x(), p.y(), p.z(), m.x(), m.y(), m.z());
    } catch (const std::exception& e) {
      node().report_error(std::string("hx/frames/static: ") + e.what());  // the previous frames stay
    }
  }

  /// The newest effector pose, read when frames are placed: the palm in the
  /// world, predicted to `state_stamp_ns` + pose_prediction_ms when asked.
  void take_pose(int64_t now_ns, int64_t state_stamp_ns) {
    if (!config_.use_platform_pose || !platform_frames_) return;
    if (!effector_in_->take_newest(effector_) || effector_.status() != hx::KINEMATICS_OK) return;
    const Eigen::Isometry3d measured = hx::to_isometry(effector_.platform_from_effector());
    if (!measured.matrix().allFinite()) {
      pose_rejected_metric_.increment();
      return;
    }
    // At rest, the mean of the estimates since it came to rest (their counts flip).
    Eigen::Isometry3d platform_from_effector = rest_filter_.filter(measured, effector_.header().stamp_ns());
    pose_averaged_metric_.set(rest_filter_.averaged());
    pose_restarts_metric_.set(rest_filter_.restarts());
    prediction_s_ = 0.0;
    if (config_.pose_prediction_s > 0.0) {
      // From the estimate's stamp to when the command is in effect; both
      // stamps are acquisition times (CLOCK_REALTIME), so a replay gives the same.
      prediction_s_ = (state_stamp_ns - effector_.header().stamp_ns()) * 1e-9 + config_.pose_prediction_s;
      if (!(prediction_s_ >= 0.0 && prediction_s_ < 0.5)) prediction_s_ = config_.pose_prediction_s;  // clocks apart
      platform_from_effector = lookup::predict_pose(
          platform_from_effector,
          lookup::beyond_noise(hx::to_eigen(effector_.linear_velocity()), config_.prediction_noise_mps),
          lookup::beyond_noise(hx::to_eigen(effector_.angular_velocity()), config_.prediction_noise_rad_s), prediction_s_);
    }
    const Eigen::Isometry3d world_from_palm =
        platform_frames_->world_from_platform * platform_from_effector * platform_frames_->effector_from_palm;
    if (!world_from_palm.matrix().allFinite()) {  // a non-finite pose or velocity: not a place for the hand
      pose_rejected_metric_.increment();
      return;
    }
    world_from_palm_topic_ = world_from_palm;
    effector_seq_ = effector_.header().seq();
    effector_stamp_ns_ = effector_.header().stamp_ns();
    pose_watchdog_.feed(now_ns);
    pose_from_platform_ = true;
  }

  /// A glove state: the frames it places (every state, or when the rate
  /// limit command_rate_hz is due).
  void on_state(const hx::GloveState& state, const hx::Received& received) {
    // Latched, and written again when a new reader matches: a late joiner's
    // transient-local delivery was seen to go missing once in ~10 launches.
    tables_out_.write_again_for_new_readers(tables_message_);
    if (!config_.every_state && !schedule_.due(received.receive_ns)) return;
    // The commands name the glove's writer (one is followed: one-writer input).
    state_sample_ = received.sample;
    take_pose(received.receive_ns, state.header().stamp_ns());
    pose_metric_.set(pose_from_platform_ ? 1.0 : 0.0);
    for (int f = 0; f < kFingers; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      glove_.bend[fs] = state.fingers()[fs].bend();
      glove_.abduction[fs] = state.fingers()[fs].abduction();
    }
    glove_.abduction[0] = state.thumb_cmc_abduction();
    glove_.thumb_cmc_flex = state.thumb_cmc_flexion();
    publish_grasp(state);
    const Eigen::Isometry3d& world_from_palm = pose_from_platform_ ? world_from_palm_topic_ : config_.fixed_world_from_palm;
    hand::forward_kinematics(model_, world_from_palm, glove_, data_);
    frames_.model_version(tables_.version);
    frames_.glove_state_seq(state.header().seq());
    frames_.proxies_wanted(config_.lookup.inverse.mode == lookup::GoalMode::god_object);
    frames_.effector_seq(pose_from_platform_ ? effector_seq_ : 0);
    frames_.effector_stamp_ns(pose_from_platform_ ? effector_stamp_ns_ : 0);
    frames_.pose_prediction_s(pose_from_platform_ ? prediction_s_ : 0.0);
    for (int f = 0; f < kFingers; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      hx::to_msg(data_.world_from_curve[fs], frames_.world_from_curve()[fs]);
      hx::to_msg(data_.fingertip_world[fs], frames_.fingertip_world()[fs]);
    }
    const int64_t frame_stamp_ns = hx::realtime_ns();
    frames_out_.write(frames_, frame_stamp_ns);
    const int64_t deadline_ns = received.receive_ns + config_.answer_timeout_ns;
    history_.add({frames_out_.last_seq(), frame_stamp_ns, state.header().seq(), data_.world_from_curve,
                  data_.fingertip_world, pose_from_platform_ ? effector_stamp_ns_ : 0, deadline_ns});
    // Each frame has its own deadline: at the glove's 100 Hz a frame comes
    // before the previous one's 16.7 ms are up, and re-arming for it would
    // put off the safe command as long as states keep coming.
    if (unanswered_seq_ == 0) {
      unanswered_seq_ = frames_out_.last_seq();
      answer_timer_.arm(deadline_ns);
    }
  }

  /// The moving objects the fingers are stopped on, read from this state's
  /// bends against the commands in effect, and the one the hand holds.
  void publish_grasp(const hx::GloveState& state) {
    const lookup::GraspReading reading = grasp_.read(glove_.bend, stops_);
    grasp_message_.glove_state_seq(state.header().seq());
    grasp_message_.held_object(reading.held_object);
    for (std::size_t f = 0; f < kFingers; ++f) {
      grasp_message_.finger_objects()[f] = reading.finger_objects[f];
      grasp_message_.at_stop()[f] = reading.at_stop[f];
    }
    grasp_out_.write(grasp_message_, state.header().stamp_ns());
    held_metric_.set(reading.held_object);
  }

  /// The oldest frame still waiting for hits is now `seq` (none once past
  /// the newest): the timer waits for its deadline.
  void wait_for_frame(uint64_t seq) {
    const PublishedFrame* frame = seq <= frames_out_.last_seq() ? history_.find(seq) : nullptr;
    if (frame == nullptr) {
      unanswered_seq_ = 0;
      answer_timer_.cancel();
      return;
    }
    unanswered_seq_ = seq;
    answer_timer_.arm(frame->answer_deadline_ns);
  }

  /// The scene's hits: the command answering the frame they echo.
  void on_hits(const hx::CurveHits& message, const hx::Received& received) {
    ++window_hits_;
    const PublishedFrame* answered = history_.find(message.frame_seq());
    const bool recent = answered != nullptr && message.header().stamp_ns() != 0 &&
                        frames_out_.last_seq() - answered->seq < static_cast<uint64_t>(config_.max_answer_age_frames);
    if (!recent) return;
    // Hits for a frame answer it and every older one still waiting.
    if (unanswered_seq_ != 0 && answered->seq >= unanswered_seq_) wait_for_frame(answered->seq + 1);
    targets_ = lookup::FingerTargets{};
    for (int f = 0; f < kFingers; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      const hx::CurveHit& h = message.fingers()[fs];
      hits_[fs] = hx::hand::from_message(h, tables_.fingers[fs].vertex_count());
      god_objects_[fs].point_world = hx::to_eigen(h.proxy_point());
      god_objects_[fs].contact =
          h.proxy_valid() && lookup::god_object_in_contact(god_objects_[fs].point_world, answered->fingertip_world[fs]);
      god_objects_[fs].material_id = static_cast<int>(h.material_id());
    }
    if (config_.lookup.inverse.mode == lookup::GoalMode::intersection) {
      lookup::commands_from_hits(model_, tables_, unused_materials_, config_.lookup.inverse, answered->world_from_curve,
                                 hits_, targets_);
    } else {
      lookup::commands_from_god_objects(model_, tables_, unused_materials_, config_.lookup.inverse,
                                        answered->world_from_curve, god_objects_, targets_);
    }
    int engaged = 0;
    for (int f = 0; f < kFingers; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      hx::FingerCommand& out = command_.fingers()[fs];
      const double scene_stiffness = message.fingers()[fs].stiffness();
      out.target(targets_[fs].target_bend);
      out.stiffness(targets_[fs].engaged && std::isfinite(scene_stiffness) ? std::max(0.0, scene_stiffness) : 0.0);
      out.direction(hx::FEEDBACK_PALMAR);
      out.enabled(targets_[fs].engaged);
      engaged += targets_[fs].engaged ? 1 : 0;
      stops_.object[fs] = targets_[fs].engaged && hits_[fs].hit ? hits_[fs].object_index : -1;
      stops_.target_bend[fs] = targets_[fs].target_bend;
    }
    publish_command(*answered);
    latency_.record(command_.header().stamp_ns() - answered->stamp_ns);
    if (answered->effector_stamp_ns != 0) pose_age_.record(command_.header().stamp_ns() - answered->effector_stamp_ns);
    window_finger_hits_ += static_cast<uint64_t>(engaged);
    engaged_metric_.set(engaged);
    const int64_t window_ns = received.receive_ns - window_start_ns_;
    if (window_ns >= 1'000'000'000) {
      hits_rate_metric_.set(window_hits_ * 1e9 / static_cast<double>(window_ns));
      finger_hits_metric_.set(window_finger_hits_ * 1e9 / static_cast<double>(window_ns));
      window_hits_ = window_finger_hits_ = 0;
      window_start_ns_ = received.receive_ns;
    }
  }

  /// No hits for a frame in time: no force on any finger (the safe output),
  /// answering that frame; then the next frame's deadline.
  void on_unanswered() {
    const PublishedFrame* frame = history_.find(unanswered_seq_);
    if (!frame) {
      unanswered_seq_ = 0;
      return;
    }
    for (hx::FingerCommand& out : command_.fingers()) {
      out.target(0.0);
      out.stiffness(0.0);
      out.direction(hx::FEEDBACK_PALMAR);
      out.enabled(false);
    }
    stops_ = lookup::FingerStops{};  // no stop in effect: nothing is held
    publish_command(*frame);
    unanswered_metric_.increment();
    engaged_metric_.set(0.0);
    wait_for_frame(frame->seq + 1);
  }

  void publish_command(const PublishedFrame& frame) {
    command_.frame_seq(frame.seq);
    command_.frame_stamp_ns(frame.stamp_ns);
    command_.glove_state_seq(frame.glove_state_seq);
    command_out_.write_answering(command_, state_sample_);
  }

  const ServiceConfig config_;
  eprosima::fastrtps::rtps::SampleIdentity state_sample_;  // of the newest glove state framed
  const hand::HandModel model_;
  lookup::FrameSchedule schedule_;
  hx::Output<hx::LookupTablesPubSubType>& tables_out_;
  hx::Output<hx::CurveFramesPubSubType>& frames_out_;
  hx::Output<hx::GloveCommandPubSubType>& command_out_;
  hx::Output<hx::GloveGraspPubSubType>& grasp_out_;
  hx::Timer& answer_timer_;
  hx::Watchdog& pose_watchdog_;
  lookup::PoseRestFilter rest_filter_;  // pose_rest_*: a resting hand's estimates averaged
  hx::Input<hx::EffectorStatePubSubType>* effector_in_ = nullptr;
  hx::EffectorState effector_;
  struct PlatformFrames {
    Eigen::Isometry3d world_from_platform;
    Eigen::Isometry3d effector_from_palm;
  };
  std::optional<PlatformFrames> platform_frames_;  // hx/frames/static
  hx::DurationHistogram& latency_;
  hx::DurationHistogram& pose_age_;
  hx::Gauge& hits_rate_metric_;
  hx::Gauge& finger_hits_metric_;
  hx::Gauge& engaged_metric_;
  hx::Counter& unanswered_metric_;
  hx::Gauge& pose_metric_;
  hx::Counter& pose_rejected_metric_;
  hx::Gauge& pose_averaged_metric_;
  hx::Counter& pose_restarts_metric_;
  hx::Gauge& held_metric_;  // held_object: the object index held, -1 none
  lookup::GraspDetector grasp_;
  lookup::FingerStops stops_;  // of the command in effect
  hx::GloveGrasp grasp_message_;
  lookup::LookupTables tables_;
  hx::LookupTables tables_message_;
  hand::HandData data_;
  hand::GloveParameters glove_;
  bool pose_from_platform_ = false;
  uint64_t effector_seq_ = 0;
  int64_t effector_stamp_ns_ = 0;
  double prediction_s_ = 0.0;
  Eigen::Isometry3d world_from_palm_topic_ = Eigen::Isometry3d::Identity();
  lookup::FrameHistory history_;
  uint64_t unanswered_seq_ = 0;  // the oldest frame waiting for hits (0: none), the answer timer's
  lookup::CurveHits hits_;
  lookup::GodObjects god_objects_;
  lookup::FingerTargets targets_;
  lookup::MaterialTable unused_materials_;  // stiffness comes from the scene (CurveHit.stiffness)
  hx::CurveFrames frames_;
  hx::GloveCommand command_;
  uint64_t window_hits_ = 0, window_finger_hits_ = 0;
  int64_t window_start_ns_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  return hx::run_component<LookupService>(
      argc, argv,
      {"lookup_service",
       "hx_lookup_service: glove inverse mapping. Publishes hx/lookup/{glove}/tables (latched), hx/lookup/{glove}/frames from\n"
       "hx/glove/{glove}/state (one per state; at most command_rate_hz if set), hx/glove/{glove}/command as hx/scene/{glove}/curve_hits answer them;\n"
       "hx/cable/{platform}/effector with hx/frames/static (or the config's fixed_hand_pose) places the hand. Example:\n"
       "  hx_lookup_service --config config/glove/lookup.yaml --mode god_object",
       0.0, hx::kControlPriority, "", hx::kServesGlove | hx::kServesPlatform});
}
