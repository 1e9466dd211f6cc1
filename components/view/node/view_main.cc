// hx_view — the live view's scene (issue 15, docs/live_view.md): what the
// devices do, as Foxglove's own schemas, for Foxglove's 3D panel (through
// hx bridge) and the bridge's built-in page. A viewer, not a loop: it reads
// the newest of each input when it draws (passive ports, no wake-up per
// sample) and never answers anything.
//
// Reads
//   hx/frames/static      FrameTransforms latched    world_from_platform, effector_from_palm
//   hx/cable/{platform}/effector     EffectorState control_fast (passive) the effector pose and circle
//   hx/cable/{platform}/state        CableState   control_fast  (passive) the 8 tensions
//   hx/lookup/{glove}/tables      LookupTables latched       the fingers' curves (curve frame)
//   hx/lookup/{glove}/frames      CurveFrames  control_slow  (passive) where each curve lies in the world
//   hx/scene/{glove}/curve_hits   CurveHits    control_slow  (passive) hit points, god objects
// Writes
//   hx/view/scene         foxglove::SceneUpdate latched  the scene's meshes, decimated for display
//                                                    (--max-triangles), once; again when a new
//                                                    reader matches
//   hx/view/live          foxglove::SceneUpdate control_slow  --rate (30 Hz): the platform's frame,
//                                                    strings coloured by tension, the effector
//                                                    circle, the hand (a skeleton), its curves, hits,
//                                                    god objects
//   hx/view/transforms    foxglove::FrameTransforms control_slow  --rate: world -> platform ->
//                                                    effector -> palm
//   hx/diagnostics/status ComponentStatus 1 Hz: scene_triangles, display_triangles, display_relative_cell,
//                         scene_readers, live_updates
#include <spdlog/spdlog.h>

#include <optional>
#include <string>

#include "hx/core/component.h"
#include "hx/core/config_path.h"
#include "hx/core/frame_messages.h"
#include "hx/core/msg_eigen.h"
#include "hx/scene/service_config.h"
#include "hx/view/view.h"

namespace {

namespace view = hx::view;
constexpr int64_t kReaderCheckNs = 200'000'000;

class ViewNode final : public hx::Component {
 public:
  struct Options {
    std::string service_config = hx::default_config_path("scenes/service.yaml");
    std::string scene;
    std::string platform = hx::default_config_path("cable/platform.yaml");
    std::size_t max_triangles = 60000;
  };
  struct Config {
    hx::tension::Geometry geometry;
    std::vector<hx::scene::Material> materials;
    view::DecimatedScene scene;
  };
  static void add_options(CLI::App& app, Options& o) {
    app.add_option("--scene", o.scene,
                   "Scene file (YAML) to show (default: the one config/scenes/service.yaml names, as the scene "
                   "service loads)");
    app.add_option("--service-config", o.service_config, "The scene service's configuration, for its scene file")
        ->capture_default_str();
    app.add_option("--platform-config", o.platform, "The platform's geometry (frame, tension limits), YAML")->capture_default_str();
    app.add_option("--max-triangles", o.max_triangles,
                   "Display budget of hx/view/scene: the scene is decimated (vertex clustering) to at most this")
        ->capture_default_str()
        ->check(CLI::Range(100, 2'000'000));
  }
  static Config configure(const Options& o, hx::NodeOptions& node) {
    if (node.rate_hz <= 0.0) node.rate_hz = 30.0;
    Config c;
    c.geometry = hx::tension::load_geometry_file(o.platform);
    std::string scene = o.scene;
    if (scene.empty()) scene = hx::scene::load_service_config(o.service_config).scene_file;  // as the service reads it
    int64_t last_print = 0;
    auto progress = [&](const hx::scene::LoadProgress& pr) {
      const int64_t now = hx::monotonic_ns();
      if (pr.stage != "done" && pr.done != pr.total && now - last_print < 200'000'000) return;
      last_print = now;
      std::fprintf(stderr, "view: loading %-8s %4zu/%-4zu %s\n", pr.stage.c_str(), pr.done, pr.total, pr.item.c_str());
    };
    const hx::scene::SceneModel model = hx::scene::load_scene(scene, progress);
    c.materials = model.materials;
    c.scene = view::decimate_scene(model, o.max_triangles);
    spdlog::info("view: {} ({} triangles) shown as {} triangles (each collider on cells of 1/{:.0f} of its size), "
                 "{} meshes",
                 scene, c.scene.triangles_in, c.scene.triangles_out, 1.0 / c.scene.relative_cell, c.scene.meshes.size());
    return c;
  }

  ViewNode(hx::NodeRuntime& node, const Config& config)
      : Component(node),
        geometry_(config.geometry),
        scene_out_(output(hx::topics::kViewScene)),
        live_out_(output(hx::topics::kViewLive)),
        transforms_out_(output(hx::topics::kViewTransforms)),
        check_(timer([this](int64_t now_ns) { check_readers(now_ns); })),
        readers_metric_(node.gauge("scene_readers")),
        live_metric_(node.counter("live_updates")) {
    node.gauge("scene_triangles").set(static_cast<double>(config.scene.triangles_in));
    node.gauge("display_triangles").set(static_cast<double>(config.scene.triangles_out));
    node.gauge("display_relative_cell").set(config.scene.relative_cell);
    scene_message_ = view::scene_update(config.scene, config.materials, hx::realtime_ns());
    scene_out_.write(scene_message_);
    hx::InputOptions passive;
    passive.passive = true;
    effector_in_ = &input(hx::topics::kCableEffector, [](const hx::EffectorState&, const hx::Received&) {}, passive);
    cable_in_ = &input(hx::topics::kCableState, [](const hx::CableState&, const hx::Received&) {}, passive);
    curve_frames_in_ = &input(hx::topics::kCurveFrames, [](const hx::CurveFrames&, const hx::Received&) {}, passive);
    hits_in_ = &input(hx::topics::kCurveHits, [](const hx::CurveHits&, const hx::Received&) {}, passive);
    tables_in_ = &input(hx::topics::kLookupTables, [](const hx::LookupTables&, const hx::Received&) {}, passive);
    tree_in_ = &input(hx::topics::kFramesStatic, [](const hx::FrameTransforms&, const hx::Received&) {}, passive);
    check_.arm(hx::monotonic_ns() + kReaderCheckNs);
  }

  bool periodic() const override { return true; }

  void cycle(int64_t) override {
    read_inputs();
    const int64_t now = hx::realtime_ns();
    view::LiveInputs in;
    in.geometry = &geometry_;
    if (effector_) in.effector = effector_;
    if (tension_) in.tension_n = tension_;
    if (tables_ && curve_frames_) in.hand = hand();
    live_ = view::live_update(in, now);
    live_out_.write(live_);
    transforms_ = view::frame_transforms(world_from_platform_,
                                         effector_ ? std::optional<Eigen::Isometry3d>(platform_from_effector_)
                                                   : std::nullopt,
                                         effector_from_palm_, now);
    transforms_out_.write(transforms_);
    live_metric_.set(live_out_.last_seq());
  }

 private:
  void read_inputs() {
    if (tree_in_->take_newest(tree_)) {
      try {
        const hx::FrameTree tree = hx::from_message(tree_);
        world_from_platform_ = tree.get(hx::frames::kWorld, hx::frames::platform(devices()));
        effector_from_palm_ = tree.get(hx::frames::effector(devices()), hx::frames::palm(devices()));
      } catch (const std::exception& e) {
        node().report_error(std::string("hx/frames/static: ") + e.what());
      }
    }
    if (effector_in_->take_newest(effector_msg_) && effector_msg_.status() == hx::KINEMATICS_OK) {
      const Eigen::Isometry3d pose = hx::to_isometry(effector_msg_.platform_from_effector());
      if (pose.matrix().allFinite() && std::isfinite(effector_msg_.grasp_radius_m())) {
        platform_from_effector_ = pose;
        hx::tension::EffectorPose p;
        p.position_m = pose.translation();
        p.orientation = Eigen::Quaterniond(pose.linear());
        p.grasp_radius_m = effector_msg_.grasp_radius_m();
        effector_ = p;
      }
    }
    if (cable_in_->take_newest(cable_)) {
      std::array<double, hx::tension::kStringCount> t{};
      for (std::size_t i = 0; i < t.size(); ++i) t[i] = cable_.tension_n()[i];
      tension_ = t;
    }
    if (tables_in_->take_newest(tables_msg_)) tables_ = tables_msg_;
    if (curve_frames_in_->take_newest(curve_frames_msg_)) curve_frames_ = curve_frames_msg_;
    if (hits_in_->take_newest(hits_msg_)) hits_ = hits_msg_;
  }

  /// The hand in the world: each curve's samples placed by the newest frames.
  std::array<view::LiveInputs::Finger, view::kFingers> hand() const {
    std::array<view::LiveInputs::Finger, view::kFingers> out;
    const bool hits_match = hits_ && hits_->frame_seq() == curve_frames_->header().seq();
    for (std::size_t f = 0; f < out.size(); ++f) {
      const Eigen::Isometry3d world_from_curve = hx::to_isometry(curve_frames_->world_from_curve()[f]);
      out[f].base_world = world_from_curve.translation();
      for (const hx::Vector3& p : tables_->curves()[f].points()) out[f].curve_world.push_back(world_from_curve * hx::to_eigen(p));
      out[f].fingertip_world = hx::to_eigen(curve_frames_->fingertip_world()[f]);
      if (hits_ && (hits_match || hits_->frame_seq() + 3 >= curve_frames_->header().seq())) {
        const hx::CurveHit& h = hits_->fingers()[f];
        if (h.hit()) out[f].hit_world = hx::to_eigen(h.point());
        if (h.proxy_valid()) out[f].proxy_world = hx::to_eigen(h.proxy_point());
      }
    }
    return out;
  }

  void check_readers(int64_t now_ns) {
    readers_metric_.set(scene_out_.write_again_for_new_readers(scene_message_));
    check_.arm(now_ns + kReaderCheckNs);
  }

  const hx::tension::Geometry geometry_;
  hx::Output<foxglove::SceneUpdatePubSubType>& scene_out_;
  hx::Output<foxglove::SceneUpdatePubSubType>& live_out_;
  hx::Output<foxglove::FrameTransformsPubSubType>& transforms_out_;
  hx::Timer& check_;
  hx::Gauge& readers_metric_;
  hx::Counter& live_metric_;
  hx::Input<hx::EffectorStatePubSubType>* effector_in_ = nullptr;
  hx::Input<hx::CableStatePubSubType>* cable_in_ = nullptr;
  hx::Input<hx::CurveFramesPubSubType>* curve_frames_in_ = nullptr;
  hx::Input<hx::CurveHitsPubSubType>* hits_in_ = nullptr;
  hx::Input<hx::LookupTablesPubSubType>* tables_in_ = nullptr;
  hx::Input<hx::FrameTransformsPubSubType>* tree_in_ = nullptr;
  foxglove::SceneUpdate scene_message_, live_;
  foxglove::FrameTransforms transforms_;
  // The newest inputs (the loop's thread only).
  hx::FrameTransforms tree_;
  hx::EffectorState effector_msg_;
  hx::CableState cable_;
  hx::LookupTables tables_msg_;
  hx::CurveFrames curve_frames_msg_;
  hx::CurveHits hits_msg_;
  std::optional<hx::LookupTables> tables_;
  std::optional<hx::CurveFrames> curve_frames_;
  std::optional<hx::CurveHits> hits_;
  std::optional<hx::tension::EffectorPose> effector_;
  std::optional<std::array<double, hx::tension::kStringCount>> tension_;
  Eigen::Isometry3d world_from_platform_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d platform_from_effector_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d effector_from_palm_ = Eigen::Isometry3d::Identity();
};

}  // namespace

int main(int argc, char** argv) {
  return hx::run_component<ViewNode>(
      argc, argv,
      {"view",
       "hx_view: the live view's scene, as Foxglove's own schemas (docs/live_view.md). Publishes the\n"
       "scene's meshes decimated for display on hx/view/scene (latched), the platform's strings coloured\n"
       "by tension, the effector and the hand's curves, hits and god objects on hx/view/live, and the\n"
       "frames on hx/view/transforms, at --rate (30 Hz). Open them in Foxglove's 3D panel through\n"
       "hx bridge, or on the bridge's page. Example:\n"
       "  hx_view --scene config/scenes/paper_scale.yaml",
       30.0, 0, "", hx::kServesGlove | hx::kServesPlatform});
}
