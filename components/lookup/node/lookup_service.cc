// hx_lookup_service — the glove loop's inverse-mapping service (seed 000,
// sections VI–VIII): builds the lookup tables from the hand model, places the
// curves from the glove state and the hand pose, and turns the scene's curve
// hits into finger targets and stiffness.
//
// Reads
//   hx/glove/state        GloveState   control_slow  100 Hz (gateway)
//   hx/hand/pose          HandPose     control_fast  (optional; without a valid pose
//                                                    for pose_timeout_ms: fixed_hand_pose)
//   hx/scene/curve_hits   CurveHits    control_slow  30 Hz, echoes frame_seq
// Writes
//   hx/lookup/tables      LookupTables latched       at start-up, again when a new reader matches
//   hx/lookup/frames      CurveFrames  control_slow  30 Hz (command_rate_hz)
//   hx/glove/command      GloveCommand control_slow  30 Hz, one per frame, carrying the
//                                                    frame_seq / frame_stamp_ns it answers
//   hx/diagnostics/status ComponentStatus 1 Hz: latency_p50_us / latency_p99_us
//                         (frame stamp → command), curve_hits_per_s, finger_hits_per_s,
//                         engaged_fingers, unanswered_frames, pose_from_topic
//
// Each cycle: publish the frames placed from the newest glove state, wait up to
// half a period for the scene's hits that echo them, then publish the command
// (intersection: γ from the hit segment/fraction; god object: γ from the
// closest curve point to CurveHit.proxy_point, in contact while the proxy is held
// back from the frame's fingertip by more than 0.1 mm). Stiffness is the hit's
// CurveHit.stiffness (the scene's material table). No hit, or hits older than
// max_answer_age_frames → stiffness 0 for that finger.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "hx/core/clock.h"
#include "hx/core/config.h"
#include "hx/core/loop.h"
#include "hx/core/node.h"
#include "hx/core/stop.h"
#include "hx/core/topic_io.h"
#include "hx/glovePubSubTypes.h"
#include "hx/handPubSubTypes.h"
#include "hx/hand/forward_kinematics.h"
#include "hx/lookup/analytic_world.h"
#include "hx/lookup/inverse_mapping.h"
#include "lookup_messages.h"

namespace {

namespace hand = hx::hand;
namespace lookup = hx::lookup;
constexpr int kFingers = hand::kFingerCount;

struct ServiceConfig {
  lookup::LookupServiceConfig lookup;
  std::string hand_model_path;
  hand::Side side = hand::Side::right;
  double command_rate_hz = 30.0;
  int max_answer_age_frames = 3;
  int64_t pose_timeout_ns = 200'000'000;
  bool use_hand_pose_topic = true;
  Eigen::Isometry3d fixed_world_from_palm = Eigen::Isometry3d::Identity();
};

std::string directory_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

ServiceConfig load_service_config(const std::string& path) {
  const hx::ConfigNode root = hx::load_config(path);
  ServiceConfig c;
  c.lookup = lookup::load_lookup_service_config(root);  // checks every key
  const std::string model = root.get<std::string>("hand_model");
  c.hand_model_path = model.rfind('/', 0) == 0 ? model : directory_of(path) + "/" + model;
  const std::string side = root.get_or<std::string>("side", "right");
  if (side == "left") c.side = hand::Side::left;
  else if (side != "right") root.child("side").fail("expected 'right' or 'left', got '" + side + "'");
  c.command_rate_hz = root.get_in_range_or<double>("command_rate_hz", 1.0, 200.0, 30.0);
  c.max_answer_age_frames = root.get_in_range_or<int>("max_answer_age_frames", 1, 100, 3);
  c.pose_timeout_ns = static_cast<int64_t>(root.get_in_range_or<double>("pose_timeout_ms", 1.0, 1e5, 200.0) * 1e6);
  c.use_hand_pose_topic = root.get_or<bool>("use_hand_pose_topic", true);
  c.fixed_world_from_palm = lookup::load_pose(root.child("fixed_hand_pose"));
  return c;
}

/// The frames published recently, by seq (the hits echo one of them).
struct PublishedFrame {
  uint64_t seq = 0;
  int64_t stamp_ns = 0;
  lookup::CurveFrames world_from_curve;
  std::array<Eigen::Vector3d, kFingers> fingertip_world;
};

/// A god object is in contact when a surface holds it back from the fingertip
/// it follows (in free space a proxy coincides with its fingertip).
constexpr double kGodObjectHeldBackM = 1e-4;

class FrameHistory {
 public:
  void add(const PublishedFrame& frame) { frames_[frame.seq % frames_.size()] = frame; }
  const PublishedFrame* find(uint64_t seq) const {
    const PublishedFrame& f = frames_[seq % frames_.size()];
    return f.seq == seq && seq != 0 ? &f : nullptr;
  }

 private:
  std::array<PublishedFrame, 32> frames_{};
};

int run(hx::NodeRuntime& node, const ServiceConfig& config, const hand::HandModel& model) {
  hx::Participant& p = node.participant();
  hx::Wakeup hits_wakeup;
  hx::Reader<hx::GloveStatePubSubType> state_in(p, "hx/glove/state", "control_slow", nullptr,
                                                node.input_deadline_sink());
  hx::Reader<hx::HandPosePubSubType> pose_in(p, "hx/hand/pose", "control_fast");
  hx::Reader<hx::CurveHitsPubSubType> hits_in(p, "hx/scene/curve_hits", "control_slow", &hits_wakeup);
  hx::Writer<hx::LookupTablesPubSubType> tables_out(p, "hx/lookup/tables", "latched", node.name());
  hx::Writer<hx::CurveFramesPubSubType> frames_out(p, "hx/lookup/frames", "control_slow", node.name());
  hx::Writer<hx::GloveCommandPubSubType> command_out(p, "hx/glove/command", "control_slow", node.name());

  hx::DurationHistogram& latency = node.histogram("latency");
  std::atomic<double>& hits_rate_metric = node.metric("curve_hits_per_s");
  std::atomic<double>& finger_hits_metric = node.metric("finger_hits_per_s");
  std::atomic<double>& engaged_metric = node.metric("engaged_fingers");
  std::atomic<double>& unanswered_metric = node.metric("unanswered_frames");
  std::atomic<double>& pose_metric = node.metric("pose_from_topic");

  // Tables (latched). The model is fixed for the process; a new model means a restart,
  // and rebuild_if_changed() keeps the version honest if that ever changes.
  lookup::LookupTables tables;
  hx::LookupTables tables_message;
  lookup::rebuild_if_changed(model, config.lookup.lookup, tables);
  {
    std::array<Eigen::Isometry3d, kFingers> palm_from_curve;
    place_curves(model, Eigen::Isometry3d::Identity(), hand::GloveParameters{}, palm_from_curve);
    hand::HandData grasp(model);
    hand::GloveParameters closed;
    closed.bend.fill(1.0);
    hand::forward_kinematics(model, Eigen::Isometry3d::Identity(), closed, grasp);
    std::array<double, kFingers> radius{};
    for (int f = 0; f < kFingers; ++f) radius[static_cast<std::size_t>(f)] = hand::power_grasp_radius_m(model, grasp, f);
    lookup::to_message(tables, palm_from_curve, radius, tables_message);
    tables_out.write(tables_message);
    spdlog::info("published hx/lookup/tables: version {:016x}, {} samples per finger", tables.version,
                 tables.options.samples);
  }
  int tables_readers = 0;

  hand::HandData data(model);
  hand::GloveParameters glove;
  hx::GloveState state;
  hx::HandPose pose;
  hx::CurveHits hits_message;
  hx::CurveFrames frames_message;
  hx::GloveCommand command;
  bool have_state = false, have_hits = false;
  int64_t last_pose_ns = 0;
  Eigen::Isometry3d world_from_palm_topic = config.fixed_world_from_palm;
  FrameHistory history;
  lookup::CurveHits hits;
  lookup::GodObjects god_objects;
  lookup::FingerTargets targets;
  lookup::MaterialTable unused_materials;  // stiffness comes from the scene (CurveHit.stiffness)

  uint64_t hits_received = 0, finger_hits = 0, unanswered = 0;
  uint64_t window_hits = 0, window_finger_hits = 0;
  int64_t window_start_ns = hx::monotonic_ns();
  const int64_t period_ns = static_cast<int64_t>(std::llround(1e9 / config.command_rate_hz));

  hx::FixedRateLoop loop(period_ns, node.loop_statistics());
  node.set_state(hx::NodeState::kRunning);
  while (loop.wait_next(node.stop_flag())) {
    const int64_t now = hx::monotonic_ns();
    // Latched, and written again when a new reader matches: a late joiner's
    // transient-local delivery was seen to go missing once in ~10 launches.
    const int readers = tables_out.matched_readers();
    if (readers > tables_readers) tables_out.write(tables_message);
    tables_readers = readers;
    if (state_in.take_latest(state)) have_state = true;
    if (pose_in.take_latest(pose) && pose.valid() && config.use_hand_pose_topic) {
      world_from_palm_topic = hx::to_isometry(pose.world_from_palm());
      last_pose_ns = now;
    }
    const bool pose_fresh = last_pose_ns != 0 && now - last_pose_ns <= config.pose_timeout_ns;
    pose_metric.store(pose_fresh ? 1.0 : 0.0);
    if (!have_state) continue;  // nothing to place yet

    // 1. Frames from the newest glove state.
    for (int f = 0; f < kFingers; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      glove.bend[fs] = state.fingers()[fs].bend();
      glove.abduction[fs] = state.fingers()[fs].abduction();
    }
    glove.abduction[0] = state.thumb_cmc_abduction();
    glove.thumb_cmc_flex = state.thumb_cmc_flexion();
    const Eigen::Isometry3d& world_from_palm = pose_fresh ? world_from_palm_topic : config.fixed_world_from_palm;
    hand::forward_kinematics(model, world_from_palm, glove, data);
    frames_message.model_version(tables.version);
    frames_message.glove_state_seq(state.header().seq());
    for (int f = 0; f < kFingers; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      hx::to_msg(data.world_from_curve[fs], frames_message.world_from_curve()[fs]);
      hx::to_msg(data.fingertip_world[fs], frames_message.fingertip_world()[fs]);
    }
    const int64_t frame_stamp_ns = hx::realtime_ns();
    frames_out.write(frames_message, frame_stamp_ns);
    history.add({frames_out.last_seq(), frame_stamp_ns, data.world_from_curve, data.fingertip_world});

    // 2. Wait (at most half a period) for the hits that answer these frames.
    const int64_t give_up_ns = now + period_ns / 2;
    while (!node.stop_requested()) {
      while (hits_in.take_next(hits_message)) {
        have_hits = true;
        ++hits_received;
        ++window_hits;
      }
      if (have_hits && hits_message.frame_seq() == frames_out.last_seq()) break;
      const int64_t left_ns = give_up_ns - hx::monotonic_ns();
      if (left_ns <= 0) break;
      hits_wakeup.wait_for(std::chrono::nanoseconds(std::min<int64_t>(left_ns, 5'000'000)));
    }

    // 3. The command answering the newest hits (stiffness 0 when none is recent).
    const PublishedFrame* answered = have_hits ? history.find(hits_message.frame_seq()) : nullptr;
    const bool recent = answered != nullptr &&
                        frames_out.last_seq() - answered->seq < static_cast<uint64_t>(config.max_answer_age_frames) &&
                        hits_message.header().stamp_ns() != 0;
    targets = lookup::FingerTargets{};
    if (recent) {
      for (int f = 0; f < kFingers; ++f) {
        const auto fs = static_cast<std::size_t>(f);
        const hx::CurveHit& h = hits_message.fingers()[fs];
        hits[fs].hit = h.hit() && h.segment() + 1 < static_cast<uint32_t>(tables.fingers[fs].vertex_count());
        hits[fs].segment = static_cast<int>(h.segment());
        hits[fs].fraction = std::clamp(h.fraction(), 0.0, 1.0);
        hits[fs].point_world = hx::to_eigen(h.point());
        hits[fs].normal_world = hx::to_eigen(h.normal());
        hits[fs].material_id = static_cast<int>(h.material_id());
        god_objects[fs].point_world = hx::to_eigen(h.proxy_point());
        god_objects[fs].contact =
            h.proxy_valid() && (god_objects[fs].point_world - answered->fingertip_world[fs]).norm() > kGodObjectHeldBackM;
        god_objects[fs].material_id = static_cast<int>(h.material_id());
      }
      if (config.lookup.inverse.mode == lookup::GoalMode::intersection) {
        lookup::commands_from_hits(model, tables, unused_materials, config.lookup.inverse, answered->world_from_curve,
                                   hits, targets);
      } else {
        lookup::commands_from_god_objects(model, tables, unused_materials, config.lookup.inverse,
                                          answered->world_from_curve, god_objects, targets);
      }
      command.frame_seq(answered->seq);
      command.frame_stamp_ns(answered->stamp_ns);
    } else {
      ++unanswered;
      command.frame_seq(frames_out.last_seq());
      command.frame_stamp_ns(frame_stamp_ns);
    }
    int engaged = 0;
    for (int f = 0; f < kFingers; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      hx::FingerCommand& out = command.fingers()[fs];
      const double scene_stiffness = recent ? hits_message.fingers()[fs].stiffness() : 0.0;
      out.target(targets[fs].target_bend);
      out.stiffness(targets[fs].engaged && std::isfinite(scene_stiffness) ? std::max(0.0, scene_stiffness) : 0.0);
      out.direction(hx::FEEDBACK_PALMAR);
      out.enabled(targets[fs].engaged);
      engaged += targets[fs].engaged ? 1 : 0;
    }
    finger_hits += static_cast<uint64_t>(engaged);
    window_finger_hits += static_cast<uint64_t>(engaged);
    command_out.write(command);
    if (recent) latency.record(command.header().stamp_ns() - answered->stamp_ns);

    engaged_metric.store(engaged);
    unanswered_metric.store(static_cast<double>(unanswered));
    const int64_t window_ns = now - window_start_ns;
    if (window_ns >= 1'000'000'000) {
      hits_rate_metric.store(window_hits * 1e9 / static_cast<double>(window_ns));
      finger_hits_metric.store(window_finger_hits * 1e9 / static_cast<double>(window_ns));
      window_hits = window_finger_hits = 0;
      window_start_ns = now;
    }
  }
  spdlog::info("lookup service: {} commands, {} curve-hit samples, {} finger hits, {} unanswered frames",
               command_out.last_seq(), hits_received, finger_hits, unanswered);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "hx_lookup_service: glove inverse mapping. Publishes hx/lookup/tables (latched), hx/lookup/frames and\n"
      "hx/glove/command at 30 Hz from hx/glove/state, hx/hand/pose (or the config's fixed_hand_pose) and\n"
      "hx/scene/curve_hits. Example:\n"
      "  hx_lookup_service --config config/glove/lookup.yaml --mode god_object"};
  hx::NodeOptions node_options;
  node_options.name = "lookup_service";
  std::string config_path = std::string(HX_SOURCE_DIR) + "/config/glove/lookup.yaml";
  std::string mode;
  hx::add_node_options(app, node_options);
  app.add_option("--config", config_path, "Lookup service YAML (samples, mode, hand_model, fixed_hand_pose, ...)")
      ->capture_default_str();
  app.add_option("--mode", mode, "Override the config's mode")->check(CLI::IsMember({"intersection", "god_object"}));
  CLI11_PARSE(app, argc, argv);
  int code = 0;
  try {
    ServiceConfig config = load_service_config(config_path);
    if (mode == "intersection") config.lookup.inverse.mode = lookup::GoalMode::intersection;
    if (mode == "god_object") config.lookup.inverse.mode = lookup::GoalMode::god_object;
    const hand::HandModel right = hand::load_hand_model_file(config.hand_model_path);
    const hand::HandModel model = config.side == hand::Side::left ? hand::mirrored(right) : right;
    node_options.rate_hz = config.command_rate_hz;
    hx::NodeRuntime node(node_options);
    spdlog::info("lookup service: mode {}, hand {} ({}), config {}",
                 config.lookup.inverse.mode == lookup::GoalMode::intersection ? "intersection" : "god_object",
                 config.side == hand::Side::right ? "right" : "left", config.hand_model_path, config_path);
    code = run(node, config, model);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hx_lookup_service: %s\n", e.what());
    code = 2;
  }
  hx::exit_process(code);
}
