// hx_view — the live view's scene (issue 15, docs/live_view.md): what the
// devices do, as Foxglove's own schemas, for Foxglove's 3D panel (through
// hx bridge) and the bridge's built-in page. A viewer, not a loop: it reads
// the newest of each input when it draws (passive ports, no wake-up per
// sample) and never answers anything.
//
// Reads, for every platform of --platforms (a) and glove of --gloves (right)
//   hx/frames/static      FrameTransforms latched    the frame tree (world -> platform_a, effector_a -> palm_right, ...)
//   hx/cable/{platform}/effector     EffectorState control_fast (passive) the effector pose and circle
//   hx/cable/{platform}/state        CableState   control_fast  (passive) the 8 tensions
//   hx/cable/{platform}/wrench_request WrenchRequest control_fast (passive) the force the scene asks for
//   hx/lookup/{glove}/tables      LookupTables latched       the fingers' curves (curve frame)
//   hx/lookup/{glove}/frames      CurveFrames  control_slow  (passive) where each curve lies in the world
//   hx/scene/{glove}/curve_hits   CurveHits    control_slow  (passive) hit points, god objects
//   hx/world/objects      WorldObjects control_fast  (passive) hx_world's movable objects, at their poses
// Writes
//   hx/view/scene         foxglove::SceneUpdate latched  the scene's meshes, decimated for display
//                                                    (--max-triangles), once; again when a new
//                                                    reader matches
//   hx/view/live          foxglove::SceneUpdate control_slow  --rate (30 Hz): each platform's frame,
//                                                    strings coloured by tension, the effector
//                                                    circle, the requested force (an arrow), each hand (a skeleton), its curves, hits,
//                                                    god objects; each device in its colour, labelled;
//                                                    the world's movable objects (cubes, named)
//   hx/view/transforms    foxglove::FrameTransforms control_slow  --rate: the frame tree, world ->
//                                                    platform_{p} -> effector_{p} -> palm_{g}
//   hx/diagnostics/status ComponentStatus 1 Hz: scene_triangles, display_triangles, display_relative_cell,
//                         scene_readers, live_updates
#include <spdlog/spdlog.h>

#include <deque>
#include <optional>
#include <stdexcept>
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
// hx_world steps at 1 kHz: silent this long, its objects are drawn greyed (as last published).
constexpr int64_t kWorldSilentNs = 250'000'000;

class ViewNode final : public hx::Component {
 public:
  struct Options {
    std::string service_config = hx::default_config_path("scenes/service.yaml");
    std::string scene;
    std::string platform = hx::default_config_path("cable/platform.yaml");
    std::size_t max_triangles = 60000;
    std::vector<std::string> gloves{std::string(hx::DeviceNames::kDefaultGlove)};
    std::vector<std::string> platforms{std::string(hx::DeviceNames::kDefaultPlatform)};
  };
  struct Config {
    hx::tension::Geometry geometry;
    std::vector<hx::scene::Material> materials;
    view::DecimatedScene scene;
    std::vector<std::string> gloves, platforms;
  };
  static void add_options(hx::CommandLine& app, Options& o) {
    app.add_option("--scene", o.scene,
                   "Scene file (YAML) to show (default: the one config/scenes/service.yaml names, as the scene "
                   "service loads)");
    app.add_option("--service-config", o.service_config, "The scene service's configuration, for its scene file")
        ->capture_default_str();
    app.add_option("--platform-config", o.platform, "The platform's geometry (frame, tension limits), YAML")->capture_default_str();
    app.add_option("--max-triangles", o.max_triangles,
                   "Display budget of hx/view/scene: the scene is decimated (vertex clustering) to at most this")
        ->capture_default_str()
        ->range(100, 2'000'000);
    app.add_option("--gloves", o.gloves, "The gloves to draw, each in its own colour (hx/glove/NAME/...)")
        ->delimiter(',')
        ->capture_default_str();
    app.add_option("--platforms", o.platforms,
                   "The platforms to draw, each in its own colour (hx/cable/NAME/...; one --platform-config for all)")
        ->delimiter(',')
        ->capture_default_str();
  }
  static Config configure(const Options& o, hx::NodeOptions& node) {
    if (node.rate_hz <= 0.0) node.rate_hz = 30.0;
    Config c;
    for (const auto& [option, names] : {std::pair{"--gloves", &o.gloves}, std::pair{"--platforms", &o.platforms}})
      if (const std::string e = view::device_list_error(option, *names); !e.empty()) throw std::invalid_argument(e);
    c.gloves = o.gloves;
    c.platforms = o.platforms;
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
    for (const std::string& name : config.platforms) {
      PlatformPorts& p = platforms_.emplace_back();
      p.name = name;
      hx::DeviceNames d;
      d.platform = name;
      passive.devices = &d;
      p.effector_in = &input(hx::topics::kCableEffector, [](const hx::EffectorState&, const hx::Received&) {}, passive);
      p.cable_in = &input(hx::topics::kCableState, [](const hx::CableState&, const hx::Received&) {}, passive);
      p.wrench_in = &input(hx::topics::kWrenchRequest, [](const hx::WrenchRequest&, const hx::Received&) {}, passive);
    }
    for (const std::string& name : config.gloves) {
      GlovePorts& g = gloves_.emplace_back();
      g.name = name;
      hx::DeviceNames d;
      d.glove = name;
      passive.devices = &d;
      g.curve_frames_in = &input(hx::topics::kCurveFrames, [](const hx::CurveFrames&, const hx::Received&) {}, passive);
      g.hits_in = &input(hx::topics::kCurveHits, [](const hx::CurveHits&, const hx::Received&) {}, passive);
      g.tables_in = &input(hx::topics::kLookupTables, [](const hx::LookupTables&, const hx::Received&) {}, passive);
    }
    passive.devices = nullptr;
    world_in_ = &input(hx::topics::kWorldObjects, [](const hx::WorldObjects&, const hx::Received&) {}, passive);
    tree_in_ = &input(hx::topics::kFramesStatic, [](const hx::FrameTransforms&, const hx::Received&) {}, passive);
    check_.arm(hx::monotonic_ns() + kReaderCheckNs);
  }

  bool periodic() const override { return true; }

  void cycle(int64_t) override {
    read_inputs();
    const int64_t now = hx::realtime_ns();
    view::LiveInputs in;
    std::vector<std::pair<std::string, std::optional<Eigen::Isometry3d>>> effectors;
    for (const PlatformPorts& p : platforms_) {
      view::LiveInputs::Platform& shown = in.platforms.emplace_back();
      shown.name = p.name;
      shown.geometry = &geometry_;
      shown.effector = p.effector;
      shown.tension_n = p.tension_n;
      shown.wrench_force_n = p.wrench_force_n;
      effectors.emplace_back(p.name, p.effector ? std::optional<Eigen::Isometry3d>(p.platform_from_effector)
                                                : std::nullopt);
    }
    for (const GlovePorts& g : gloves_)
      if (g.tables && g.curve_frames) in.hands.push_back({g.name, hand(g)});
    in.objects = objects_;
    in.objects_live = hx::monotonic_ns() - world_seen_ns_ < kWorldSilentNs;
    live_ = view::live_update(in, now);
    live_out_.write(live_);
    transforms_ = view::frame_transforms(tree_links_, effectors, now);
    transforms_out_.write(transforms_);
    live_metric_.set(live_out_.last_seq());
  }

 private:
  /// A platform's inputs and the newest of them (the loop's thread only).
  struct PlatformPorts {
    std::string name;
    hx::Input<hx::EffectorStatePubSubType>* effector_in = nullptr;
    hx::Input<hx::CableStatePubSubType>* cable_in = nullptr;
    hx::Input<hx::WrenchRequestPubSubType>* wrench_in = nullptr;
    hx::EffectorState effector_msg;
    hx::CableState cable;
    hx::WrenchRequest wrench;
    std::optional<Eigen::Vector3d> wrench_force_n;
    std::optional<hx::tension::EffectorPose> effector;
    std::optional<std::array<double, hx::tension::kStringCount>> tension_n;
    Eigen::Isometry3d platform_from_effector = Eigen::Isometry3d::Identity();
  };
  /// A glove's inputs and the newest of them.
  struct GlovePorts {
    std::string name;
    hx::Input<hx::CurveFramesPubSubType>* curve_frames_in = nullptr;
    hx::Input<hx::CurveHitsPubSubType>* hits_in = nullptr;
    hx::Input<hx::LookupTablesPubSubType>* tables_in = nullptr;
    hx::LookupTables tables_msg;
    hx::CurveFrames curve_frames_msg;
    hx::CurveHits hits_msg;
    std::optional<hx::LookupTables> tables;
    std::optional<hx::CurveFrames> curve_frames;
    std::optional<hx::CurveHits> hits;
  };

  void read_inputs() {
    if (tree_in_->take_newest(tree_)) {
      try {
        tree_links_ = hx::from_message(tree_).transforms();
      } catch (const std::exception& e) {
        node().report_error(std::string("hx/frames/static: ") + e.what());
      }
    }
    for (PlatformPorts& p : platforms_) read_platform(p);
    if (world_in_->take_newest(world_)) {
      world_seen_ns_ = hx::monotonic_ns();
      objects_.resize(world_.objects().size());
      for (std::size_t i = 0; i < objects_.size(); ++i) {
        const hx::WorldObject& o = world_.objects()[i];
        objects_[i].name = o.name().to_string();
        objects_[i].size_m = hx::to_eigen(o.size_m());
        objects_[i].cylinder = o.shape() == hx::WORLD_SHAPE_CYLINDER;
        objects_[i].world_from_object = hx::to_isometry(o.world_from_object());
      }
    }
    for (GlovePorts& g : gloves_) {
      if (g.tables_in->take_newest(g.tables_msg)) g.tables = g.tables_msg;
      if (g.curve_frames_in->take_newest(g.curve_frames_msg)) g.curve_frames = g.curve_frames_msg;
      if (g.hits_in->take_newest(g.hits_msg)) g.hits = g.hits_msg;
    }
  }

  static void read_platform(PlatformPorts& p) {
    if (p.effector_in->take_newest(p.effector_msg) && p.effector_msg.status() == hx::KINEMATICS_OK) {
      const Eigen::Isometry3d pose = hx::to_isometry(p.effector_msg.platform_from_effector());
      if (pose.matrix().allFinite() && std::isfinite(p.effector_msg.grasp_radius_m())) {
        p.platform_from_effector = pose;
        hx::tension::EffectorPose e;
        e.position_m = pose.translation();
        e.orientation = Eigen::Quaterniond(pose.linear());
        e.grasp_radius_m = p.effector_msg.grasp_radius_m();
        p.effector = e;
      }
    }
    if (p.wrench_in->take_newest(p.wrench)) p.wrench_force_n = hx::to_eigen(p.wrench.force_n());
    if (p.cable_in->take_newest(p.cable)) {
      std::array<double, hx::tension::kStringCount> t{};
      for (std::size_t i = 0; i < t.size(); ++i) t[i] = p.cable.tension_n()[i];
      p.tension_n = t;
    }
  }

  /// A hand in the world: each curve's samples placed by the newest frames.
  static std::array<view::LiveInputs::Finger, view::kFingers> hand(const GlovePorts& g) {
    std::array<view::LiveInputs::Finger, view::kFingers> out;
    const hx::CurveFrames& frames = *g.curve_frames;
    const bool hits_match = g.hits && g.hits->frame_seq() == frames.header().seq();
    for (std::size_t f = 0; f < out.size(); ++f) {
      const Eigen::Isometry3d world_from_curve = hx::to_isometry(frames.world_from_curve()[f]);
      out[f].base_world = world_from_curve.translation();
      for (const hx::Vector3& p : g.tables->curves()[f].points()) out[f].curve_world.push_back(world_from_curve * hx::to_eigen(p));
      out[f].fingertip_world = hx::to_eigen(frames.fingertip_world()[f]);
      if (g.hits && (hits_match || g.hits->frame_seq() + 3 >= frames.header().seq())) {
        const hx::CurveHit& h = g.hits->fingers()[f];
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
  hx::Input<hx::FrameTransformsPubSubType>* tree_in_ = nullptr;
  hx::Input<hx::WorldObjectsPubSubType>* world_in_ = nullptr;
  hx::WorldObjects world_;
  std::vector<view::LiveInputs::Object> objects_;  // as hx_world last published them
  int64_t world_seen_ns_ = 0;
  std::deque<PlatformPorts> platforms_;  // a deque: the ports stay where they are
  std::deque<GlovePorts> gloves_;
  foxglove::SceneUpdate scene_message_, live_;
  foxglove::FrameTransforms transforms_;
  hx::FrameTransforms tree_;
  std::vector<hx::FrameLink> tree_links_;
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
       "  hx_view --scene config/scenes/paper_scale.yaml --gloves right,left --platforms a,b",
       30.0});
}
