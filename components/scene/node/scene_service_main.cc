// hx_scene_service — the scene collision service: one world for every hand.
//
// Reads, per glove of --gloves                Writes, per glove
//   hx/lookup/{glove}/tables   latched          hx/scene/{glove}/curve_hits      control_slow, per frame
//   hx/lookup/{glove}/frames   control_slow, one per glove state (100 Hz sim)
// Reads, per platform of --platforms          Writes, per platform
//   hx/cable/{platform}/effector  control_fast, 1 kHz  hx/cable/{platform}/wrench_request  control_fast, per effector (echoes its seq)
//                                           hx/scene/{platform}/effector_contact control_fast, effector_contact_rate_hz (100 Hz)
//                                           hx/cable/{platform}/object_wrench   control_fast, per effector once hx_world is heard
// Reads                                       Writes
//   hx/frames/static   latched              hx/scene/info            latched, once loaded
//   hx/world/objects   control_fast (passive: the newest, read per glove frame and per effector)
//                                           hx/diagnostics/status    1 Hz
//
// One scene (one BVH, one set of FCL models) for every device it serves
// (--gloves right,left --platforms a,b; defaults: the default glove and
// platform). Driven by its inputs, each device in its own strand, so that
// no loop waits for another: each glove's CurveFrames sample is answered on
// arrival (Embree first hit along each finger's curve, plus a god-object
// proxy per fingertip), and each platform's EffectorState on arrival with
// its haptic wrench (FCL god object + spring-damper), echoing its seq. The
// god objects are each device's own; the scene is shared, read-only. Hands
// touch the scene, not each other: no hand–hand or platform–platform
// contact is modelled (docs/architecture.md, "The scene"). The scene is
// loaded once, before DDS starts, with progress on stderr; a bad scene file
// ends the service with a non-zero exit, never a half scene.
//
// Figures (hx status): curve_query, finger_proxies and haptics, the
// scene's time per query over every device of a kind; per device its count,
// frames_answered for a glove, effector_without_frames for a platform, the
// default device's unsuffixed and every other's suffixed _NAME
// (hx/scene/served_devices.h). Each device's answer latency is its own
// lookup's or solver's figure. A status carries 32 figures: 9 of the
// scene's (3 histograms of 2, load_s, triangles, second_writer_samples) and
// one count per device, so 23 devices show all their counts (beyond, the
// node names the first it leaves out).
//
// Frames (docs/frames.md): each effector pose comes in its platform's
// frame; world_from_platform is read per platform from hx/frames/static
// (hx_frames), never configured here. Until it arrives no estimate of that
// platform is answered (counted in effector_without_frames; the solver
// renders no force meanwhile). The wrench is computed in the world and sent
// in the platform's frame.
//
// The moving objects (docs/scene.md, "The effector against the moving
// objects"): each platform's answer also meets hx_world's movable boxes at
// their newest published poses (its own passive port, read when the
// effector comes, never waited for): the coupling of hx/scene/box_contact.h
// (as the demo environment's), summed with the static god object's force
// under haptics.force_limit_n, and the boxes' reactions go back to hx_world
// on object_wrench, echoing the effector's seq and the world step they were
// computed against. The effector contact report is the nearest of the
// static scene's and the boxes'. The world lost (no hx/world/objects for
// --world-timeout-ms) its boxes are not rendered and the node is degraded,
// counting it (world_losses), until the world publishes again; a box the
// hand is inside then is held back until the hand has left it.
#include <spdlog/spdlog.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "hx/core/component.h"
#include "hx/core/config_path.h"
#include "hx/core/frame_messages.h"
#include "hx/core/msg_eigen.h"
#include "hx/scene/contact.h"
#include "hx/scene/curve_query.h"
#include "hx/scene/scene_model.h"
#include "hx/scene/served_devices.h"
#include "hx/scene/service_config.h"
#include "hx/hand/curve_hit_messages.h"

namespace {

using hx::scene::kFingerCount;

using hx::scene::ServiceConfig;

using hx::to_eigen;
using hx::to_isometry;
using hx::to_msg;

// The lookup curves (latched), copied once per model version.
struct CurveSet {
  uint64_t model_version = 0;
  bool valid = false;
  std::array<std::vector<Eigen::Vector3d>, kFingerCount> points;
};

void publish_scene_info(hx::NodeRuntime&, hx::Writer<hx::SceneInfoPubSubType>& writer,
                        const hx::scene::SceneModel& model, double load_seconds) {
  hx::SceneInfo info;
  info.name(model.name.substr(0, 128));
  info.mesh_count(static_cast<uint32_t>(model.colliders.size()));
  info.collider_count(static_cast<uint32_t>(model.colliders.size()));
  info.triangle_count(model.triangle_count());
  const Eigen::AlignedBox3d bounds = model.world_bounds();
  to_msg(bounds.min(), info.bounds_min());
  to_msg(bounds.max(), info.bounds_max());
  for (const auto& m : model.materials) {
    if (info.materials().size() >= 64) break;
    hx::Material out;
    out.name(m.name.substr(0, 32));
    out.stiffness(m.glove_stiffness);
    out.friction(m.friction);
    info.materials().push_back(out);
  }
  info.load_seconds(load_seconds);
  writer.write(info);
}

// The scene's time per query, over every device of a kind (hx status: a
// query costs what the scene and the pose make it, whichever device asks;
// each device's answer latency is its lookup's or its solver's figure).
struct QueryTimes {
  explicit QueryTimes(hx::NodeRuntime& node)
      : curve(node.histogram("curve_query")),
        finger_proxies(node.histogram("finger_proxies")),
        haptics(node.histogram("haptics")) {}
  hx::DurationHistogram& curve;
  hx::DurationHistogram& finger_proxies;
  hx::DurationHistogram& haptics;
};

// hx_world's movable objects at their newest published poses and
// velocities, as one glove's curve query or one platform's answer reads
// them on its strand (docs/scene.md, "Curves against the moving objects",
// "The effector against the moving objects"). Materials by the object's
// name in this scene (movable:), else the scene's first.
struct WorldBoxes {
  hx::Input<hx::WorldObjectsPubSubType>* in = nullptr;
  hx::WorldObjects message;
  std::array<hx::scene::MovingBox, 128> boxes{};  // WorldObjects.objects' bound
  std::array<std::string, 128> names;             // whose material boxes[i] has (looked up on a change only)
  std::size_t count = 0;
};

// One glove's loop, on its own strand: its curves, its workspace and its
// count of answers (frames_answered for the default glove, suffixed _NAME
// for every other: served_devices.h).
struct GloveLoop {
  GloveLoop(std::string name_, hx::Strand& strand_, hx::Output<hx::CurveHitsPubSubType>& hits_out_,
            hx::NodeRuntime& node)
      : name(std::move(name_)),
        strand(strand_),
        hits_out(hits_out_),
        answered(node.counter(hx::scene::instance_figure("frames_answered", name, hx::DeviceNames::kDefaultGlove))) {}
  const std::string name;
  hx::Strand& strand;
  hx::Output<hx::CurveHitsPubSubType>& hits_out;
  hx::Counter& answered;
  CurveSet curves;
  hx::scene::CurveQueryWorkspace workspace{256};
  hx::scene::ContactWorkspace finger_workspace;
  std::array<hx::scene::GodObject, kFingerCount> proxies{};
  std::array<hx::scene::CurveView, kFingerCount> views{};
  std::array<hx::scene::CurveHit, kFingerCount> results{};
  hx::CurveHits hits;
  WorldBoxes world;
};

// One platform's loop, on its own strand: its god object, its place in the
// world and its count of estimates it could not place
// (effector_without_frames, suffixed _NAME but for the default platform).
struct PlatformLoop {
  PlatformLoop(std::string name_, hx::Strand& strand_, hx::Output<hx::WrenchRequestPubSubType>& wrench_out_,
               hx::Output<hx::EffectorContactPubSubType>& contact_out_, hx::NodeRuntime& node)
      : name(std::move(name_)),
        strand(strand_),
        wrench_out(wrench_out_),
        contact_out(contact_out_),
        without_frames(node.counter(
            hx::scene::instance_figure("effector_without_frames", name, hx::DeviceNames::kDefaultPlatform))),
        world_losses(node.counter(hx::scene::instance_figure("world_losses", name, hx::DeviceNames::kDefaultPlatform))),
        world_live(node.gauge(hx::scene::instance_figure("world_live", name, hx::DeviceNames::kDefaultPlatform))) {}
  const std::string name;
  hx::Strand& strand;
  hx::Output<hx::WrenchRequestPubSubType>& wrench_out;
  hx::Output<hx::EffectorContactPubSubType>& contact_out;
  hx::Counter& without_frames;
  hx::scene::ContactWorkspace effector_workspace;
  hx::scene::GodObject god_object;
  hx::scene::EffectorSample sample;
  hx::scene::EffectorContact contact;
  hx::WrenchRequest wrench;
  hx::EffectorContact contact_sample;
  int64_t last_contact_ns = 0;
  std::optional<Eigen::Isometry3d> world_from_platform;  // hx/frames/static
  WorldBoxes world;  // its own port, read on its strand
  hx::Output<hx::ObjectWrenchPubSubType>* object_wrench_out = nullptr;
  hx::scene::BoxReactions reactions;
  hx::ObjectWrench object_wrench;
  // The world lost and back (render_world): the boxes rendered this answer.
  hx::Counter& world_losses;
  hx::Gauge& world_live;
  int64_t world_seen_ns = 0;  // monotonic, the newest hx/world/objects taken (0: none yet)
  bool world_lost = false;
  std::array<bool, 128> held_back{};                  // the hand inside it when the world came back
  std::array<hx::scene::MovingBox, 128> rendered{};   // the boxes met this answer
};

/// The frame of the platform named `platform` in the lab's tree (platform_a).
std::string platform_frame(const std::string& platform) {
  hx::DeviceNames devices;
  devices.platform = platform;
  return hx::frames::platform(devices);
}

class SceneService final : public hx::Component {
 public:
  struct Options {
    std::string config_file = hx::default_config_path("scenes/service.yaml");
    std::string scene_override;
    std::string gloves{hx::DeviceNames::kDefaultGlove};
    std::string platforms{hx::DeviceNames::kDefaultPlatform};
    double world_timeout_ms = 10.0;
  };
  struct Config {
    ServiceConfig service;
    int64_t world_timeout_ns = 0;        // --world-timeout-ms
    std::vector<std::string> gloves;     // --gloves
    std::vector<std::string> platforms;  // --platforms
    std::shared_ptr<hx::scene::SceneModel> model;
    // Built here, before the node takes its SCHED_FIFO priority: the BVH
    // build (0.7 s of two threads for the paper-scale lab) at the solver's
    // priority kept it off both cores, and the cable gateway saw no command
    // for 529 ms while the scene started. Embree's worker threads start
    // here too, under normal scheduling; queries run on the caller's thread
    // (rtcIntersect on one committed scene is thread-safe: every glove's
    // strand queries the same BVH).
    std::shared_ptr<hx::scene::CurveScene> curve_scene;
    std::shared_ptr<hx::scene::ContactScene> contact_scene;
    double load_seconds = 0.0;
  };
  static void add_options(hx::CommandLine& app, Options& o) {
    app.add_option("--config", o.config_file, "Service configuration (YAML)")->capture_default_str();
    app.add_option("--scene", o.scene_override, "Scene file (YAML), overriding the one the configuration names");
    const auto device_list = [](const std::string& list) { return hx::scene::device_list_error(list); };
    app.add_option("--gloves", o.gloves,
                   "The gloves answered in this one scene, NAME[,NAME...]: hx/lookup/NAME/frames -> "
                   "hx/scene/NAME/curve_hits for each")
        ->capture_default_str()
        ->check(device_list, "NAME[,NAME...]");
    app.add_option("--platforms", o.platforms,
                   "The platforms answered in this one scene, NAME[,NAME...]: hx/cable/NAME/effector -> "
                   "hx/cable/NAME/wrench_request for each; none: no platform (its environment is another node)")
        ->capture_default_str()
        ->check(device_list, "NAME[,NAME...]");
    app.add_option("--world-timeout-ms", o.world_timeout_ms,
                   "After this long without hx/world/objects a platform's hand no longer meets the world's boxes "
                   "(hx_world killed, its host gone: a box frozen where it was would hold the hand in free space)")
        ->capture_default_str()
        ->range(1.0, 1000.0);
  }
  static Config configure(const Options& o, hx::NodeOptions&) {
    Config c;
    c.gloves = hx::scene::parse_device_list("--gloves", o.gloves);
    c.platforms = hx::scene::parse_device_list("--platforms", o.platforms);
    c.world_timeout_ns = static_cast<int64_t>(o.world_timeout_ms * 1e6);
    c.service = hx::scene::load_service_config(o.config_file, o.scene_override);
    // Load with progress on stderr (a line per stage step, one per 0.2 s at most).
    const int64_t load_start = hx::monotonic_ns();
    int64_t last_print = 0;
    auto progress = [&](const hx::scene::LoadProgress& pr) {
      const int64_t now = hx::monotonic_ns();
      if (pr.stage != "done" && pr.done != pr.total && now - last_print < 200'000'000) return;
      last_print = now;
      std::fprintf(stderr, "scene_service: loading %-8s %4zu/%-4zu %s\n", pr.stage.c_str(), pr.done, pr.total,
                   pr.item.c_str());
    };
    c.model = std::make_shared<hx::scene::SceneModel>(hx::scene::load_scene(c.service.scene_file, progress));
    c.curve_scene = std::make_shared<hx::scene::CurveScene>(*c.model);
    c.contact_scene = std::make_shared<hx::scene::ContactScene>(*c.model, c.service.contact_region);
    c.load_seconds = (hx::monotonic_ns() - load_start) * 1e-9;
    return c;
  }

  SceneService(hx::NodeRuntime& node, const Config& config)
      : Component(node),
        config_(config.service),
        world_timeout_ns_(config.world_timeout_ns),
        model_(config.model),
        curve_scene_(config.curve_scene),
        contact_scene_(config.contact_scene),
        info_out_(output(hx::topics::kSceneInfo)),
        times_(node) {
    node.gauge("load_s").set(config.load_seconds);
    node.gauge("triangles").set(static_cast<double>(model_->triangle_count()));
    spdlog::info("scene '{}' ready in {:.2f} s: {} triangles, {} colliders ({} near the workspace for contact); "
                 "{} glove(s), {} platform(s)",
                 model_->name, config.load_seconds, model_->triangle_count(), model_->colliders.size(),
                 contact_scene_->modelled_collider_count(), config.gloves.size(), config.platforms.size());
    publish_scene_info(node, info_out_, *model_, config.load_seconds);
    for (const std::string& glove : config.gloves) serve_glove(glove);
    for (const std::string& platform : config.platforms) serve_platform(platform);
    hx::InputOptions tree;  // the default strand: each platform's place is set under its own
    tree.newest_only = true;
    input(hx::topics::kFramesStatic, [this](const hx::FrameTransforms& t, const hx::Received&) { on_frame_tree(t); },
          tree);
  }

 private:
  void serve_glove(const std::string& name) {
    hx::DeviceNames devices;
    devices.glove = name;
    GloveLoop& loop = gloves_.emplace_back(name, add_strand(), output(hx::topics::kCurveHits, &devices), node());
    // The world's port first: a frame may be answered as soon as its port exists.
    hx::InputOptions world;
    world.strand = &loop.strand;
    world.passive = true;
    loop.world.in = &input(hx::topics::kWorldObjects, [](const hx::WorldObjects&, const hx::Received&) {}, world);
    hx::InputOptions tables;
    tables.strand = &loop.strand;
    tables.newest_only = true;
    tables.devices = &devices;
    input(hx::topics::kLookupTables, [this, &loop](const hx::LookupTables& t, const hx::Received&) { on_tables(loop, t); },
          tables);
    hx::InputOptions frames;
    frames.strand = &loop.strand;
    frames.devices = &devices;
    input(hx::topics::kCurveFrames, [this, &loop](const hx::CurveFrames& f, const hx::Received&) { on_frames(loop, f); },
          frames);
  }

  /// The world's objects at their newest poses into `world.boxes` (the glove's or platform's strand).
  /// True when a new state was taken.
  bool read_world(WorldBoxes& world) {
    if (!world.in->take_newest(world.message)) return false;
    world.count = std::min(world.message.objects().size(), world.boxes.size());
    for (std::size_t i = 0; i < world.count; ++i) {
      const hx::WorldObject& o = world.message.objects()[i];
      hx::scene::MovingBox& b = world.boxes[i];
      b.place(to_isometry(o.world_from_object()), to_eigen(o.size_m()), o.shape() == hx::WORLD_SHAPE_CYLINDER);
      b.linear_velocity_mps = to_eigen(o.linear_velocity());
      b.angular_velocity_radps = to_eigen(o.angular_velocity());
      if (world.names[i] != o.name().c_str()) {  // a new object here: its material by name, once
        world.names[i] = o.name().to_string();
        const int movable = model_->movable_id(world.names[i]);
        b.material_id = movable >= 0 ? model_->movable_objects[static_cast<std::size_t>(movable)].material_id : 0;
      }
      b.object_index = static_cast<int>(i);
    }
    return true;
  }

  /// The boxes this platform's hand meets now, into loop.rendered (their
  /// count): none once hx/world/objects has been silent for
  /// --world-timeout-ms (the world lost: the hand meets free space, not a box
  /// frozen where it was), and when it is back, not those the hand is then
  /// inside until it has left them (their spring would throw it out at the
  /// force limit). As the demo environment does (docs/scene.md).
  std::size_t render_world(PlatformLoop& loop) {
    const int64_t now_ns = hx::monotonic_ns();
    const auto inside = [&](const hx::scene::MovingBox& b) {
      hx::scene::BoxContact c;
      return !b.cylinder && hx::scene::sphere_box_contact(loop.sample.world_from_effector * config_.effector_shape.center_in_effector,
                                                         config_.effector_shape.radius_m, b.world_from_box,
                                                         b.half_size_m, c);
    };
    if (read_world(loop.world)) {
      if (loop.world_lost) {
        loop.world_lost = false;
        for (std::size_t i = 0; i < loop.world.count; ++i) loop.held_back[i] = inside(loop.world.boxes[i]);
        node().set_state(hx::NodeState::kRunning);
        spdlog::warn("platform {}: hx/world/objects again (step {}): the boxes are rendered again", loop.name,
                     loop.world.message.step());
      }
      loop.world_seen_ns = now_ns;
      loop.world_live.set(1.0);
    } else if (!loop.world_lost && loop.world_seen_ns > 0 && now_ns - loop.world_seen_ns > world_timeout_ns_) {
      loop.world_lost = true;
      loop.world_losses.increment();
      loop.world_live.set(0.0);
      node().set_state(hx::NodeState::kDegraded);
      spdlog::warn("platform {}: no hx/world/objects for {} ms (last step {}): the world is lost, its boxes are not "
                   "rendered",
                   loop.name, world_timeout_ns_ / 1'000'000, loop.world.message.step());
    }
    if (loop.world_lost) return 0;
    std::size_t rendered = 0;
    for (std::size_t i = 0; i < loop.world.count; ++i) {
      if (loop.held_back[i] && !(loop.held_back[i] = inside(loop.world.boxes[i])))
        spdlog::info("platform {}: the hand has left box {}: it is rendered again", loop.name, i);
      if (!loop.held_back[i]) loop.rendered[rendered++] = loop.world.boxes[i];
    }
    return rendered;
  }

  void serve_platform(const std::string& name) {
    hx::DeviceNames devices;
    devices.platform = name;
    PlatformLoop& loop =
        platforms_.emplace_back(name, add_strand(), output(hx::topics::kWrenchRequest, &devices),
                                output(hx::topics::kEffectorContact, &devices), node());
    // The world's port and the reactions' writer first: an effector may be answered as soon as its port exists.
    hx::InputOptions world;
    world.strand = &loop.strand;
    world.passive = true;
    loop.world.in = &input(hx::topics::kWorldObjects, [](const hx::WorldObjects&, const hx::Received&) {}, world);
    loop.object_wrench_out = &output(hx::topics::kObjectWrench, &devices);
    loop.object_wrench.forces().reserve(hx::scene::kMaxBoxReactions);  // no allocation per answer
    hx::InputOptions effector;
    effector.strand = &loop.strand;
    effector.counts_as_cycle = true;
    effector.devices = &devices;
    input(hx::topics::kCableEffector,
          [this, &loop](const hx::EffectorState& e, const hx::Received& r) { on_effector(loop, e, r); }, effector);
  }

  // ---- a glove's strand
  void on_tables(GloveLoop& loop, const hx::LookupTables& tables) {  // latched, on change: may allocate and log
    CurveSet& curves = loop.curves;
    for (int f = 0; f < kFingerCount; ++f) {
      curves.points[f].clear();
      for (const hx::Vector3& v : tables.curves()[f].points()) curves.points[f].push_back(to_eigen(v));
    }
    curves.model_version = tables.model_version();
    curves.valid = true;
    spdlog::info("glove {}: lookup tables version {} received ({} points per curve)", loop.name, curves.model_version,
                 curves.points[1].size());
  }

  void on_frames(GloveLoop& loop, const hx::CurveFrames& frames) {
    if (!loop.curves.valid) return;  // frames before tables: nothing to cast yet
    const auto& materials = curve_scene_->model().materials;
    const int64_t start = hx::monotonic_ns();
    for (int f = 0; f < kFingerCount; ++f) {
      loop.views[f].local_points = loop.curves.points[f].data();
      loop.views[f].point_count = loop.curves.points[f].size();
      loop.views[f].world_from_curve = to_isometry(frames.world_from_curve()[f]);
    }
    hx::scene::query_curves(*curve_scene_, loop.views, loop.workspace, loop.results);
    read_world(loop.world);
    for (int f = 0; f < kFingerCount; ++f)
      hx::scene::query_curve_boxes(loop.views[f], loop.world.boxes.data(), loop.world.count, loop.results[f]);
    const int64_t query_ns = hx::monotonic_ns() - start;
    times_.curve.record(query_ns);
    for (int f = 0; f < kFingerCount; ++f) {
      hx::CurveHit& out = loop.hits.fingers()[f];
      const hx::scene::CurveHit& r = loop.results[f];
      hx::hand::to_message(r, out);
      out.stiffness(r.hit && r.material_id >= 0 ? materials[r.material_id].glove_stiffness : 0.0);
      // The fingertip's god-object proxy, for the lookup service's god-object
      // mode (when asked for: about 90 us a finger in contact).
      if (frames.proxies_wanted()) {
        const Eigen::Vector3d goal = to_eigen(frames.fingertip_world()[f]);
        const Eigen::Vector3d proxy = hx::scene::update_god_object(*contact_scene_, config_.fingertip_proxy, goal,
                                                                   loop.finger_workspace, loop.proxies[f]);
        out.proxy_valid(loop.proxies[f].initialized);
        to_msg(proxy, out.proxy_point());
      } else {
        loop.proxies[f] = hx::scene::GodObject{};  // restarts at the fingertip when asked for again
        out.proxy_valid(false);
        to_msg(Eigen::Vector3d::Zero(), out.proxy_point());
      }
    }
    times_.finger_proxies.record(hx::monotonic_ns() - start - query_ns);
    loop.hits.frame_seq(frames.header().seq());
    loop.hits.frame_stamp_ns(frames.header().stamp_ns());
    loop.hits.query_ns(query_ns);
    loop.hits_out.write(loop.hits);
    loop.answered.increment();
  }

  // ---- the default strand: the tree, placed into each platform's strand
  void on_frame_tree(const hx::FrameTransforms& message) {  // latched, on change: may allocate and log
    hx::FrameTree tree;
    try {
      tree = hx::from_message(message);
    } catch (const std::exception& e) {
      node().report_error(std::string("hx/frames/static: ") + e.what());  // the previous tree stays
      return;
    }
    for (PlatformLoop& platform : platforms_) {
      const std::string frame = platform_frame(platform.name);
      const std::optional<Eigen::Isometry3d> world_from_platform = tree.find(hx::frames::kWorld, frame);
      if (!world_from_platform) {  // this platform keeps its previous place
        node().report_error("hx/frames/static: no " + std::string(hx::frames::kWorld) + " <- " + frame +
                            " for platform " + platform.name + " (config/frames.yaml)");
        continue;
      }
      const Eigen::Vector3d p = world_from_platform->translation();
      spdlog::info("frames from {}: platform {}: world_from_{} position [{:.4f}, {:.4f}, {:.4f}] m",
                   message.header().source().to_string(), platform.name, frame, p.x(), p.y(), p.z());
      if (!config_.contact_region.contains(p))
        spdlog::warn("platform {}: its origin [{:.3f}, {:.3f}, {:.3f}] is outside contact_region_m: no contact is "
                     "modelled there",
                     platform.name, p.x(), p.y(), p.z());
      with(platform.strand, [&] { platform.world_from_platform = world_from_platform; });
    }
  }

  // ---- a platform's strand
  void on_effector(PlatformLoop& loop, const hx::EffectorState& effector, const hx::Received& received) {
    if (effector.status() != hx::KINEMATICS_OK) return;
    if (!loop.world_from_platform) {
      loop.without_frames.increment();
      return;  // no world_from_platform yet: nothing to place the effector in the scene with
    }
    const int64_t start = hx::monotonic_ns();
    const Eigen::Matrix3d world_r_platform = loop.world_from_platform->linear();
    loop.sample.world_from_effector = *loop.world_from_platform * to_isometry(effector.platform_from_effector());
    loop.sample.linear_velocity_m_per_s = world_r_platform * to_eigen(effector.linear_velocity());
    const hx::scene::Wrench7 static_wrench = hx::scene::render_haptic_wrench(
        *contact_scene_, config_.haptics, loop.sample, loop.effector_workspace, loop.god_object);
    const std::size_t rendered = render_world(loop);
    const hx::scene::Wrench7 w =
        hx::scene::add_box_contacts(static_wrench, config_.effector_shape, config_.box_coupling,
                                    config_.haptics.force_limit_n, loop.sample, loop.rendered.data(), rendered,
                                    loop.reactions);
    // Computed in the world, about the effector origin; sent in the
    // platform's frame, where the solver maps it onto the strings.
    loop.wrench.effector_seq(effector.header().seq());
    to_msg(world_r_platform.transpose() * w.head<3>(), loop.wrench.force_n());
    to_msg(world_r_platform.transpose() * w.segment<3>(3), loop.wrench.moment_nm());
    loop.wrench.grasp_force_n(w[6]);
    loop.wrench.grasp_enabled(true);
    loop.wrench_out.write(loop.wrench, effector.header().stamp_ns());  // the answer first, the reactions after
    if (loop.world.message.step() > 0) write_reactions(loop, effector);
    times_.haptics.record(hx::monotonic_ns() - start);
    if (received.receive_ns - loop.last_contact_ns < config_.effector_contact_period_ns) return;
    loop.last_contact_ns = received.receive_ns;
    hx::scene::effector_contact(*contact_scene_, config_.effector_shape, loop.sample.world_from_effector, 0.1,
                                loop.effector_workspace, loop.contact);
    hx::scene::effector_box_contact(config_.effector_shape, loop.sample.world_from_effector, loop.rendered.data(),
                                    rendered, 0.1, loop.contact);  // the nearest of the two
    hx::EffectorContact& report = loop.contact_sample;
    report.effector_seq(effector.header().seq());
    report.in_contact(loop.contact.in_contact);
    to_msg(loop.contact.world_point, report.point());
    to_msg(loop.contact.world_normal, report.normal());
    report.penetration_m(loop.contact.penetration_depth_m);
    report.distance_m(loop.contact.closest_distance_m);
    report.material_id(loop.contact.material_id >= 0 ? static_cast<uint32_t>(loop.contact.material_id) : 0);
    to_msg(loop.sample.world_from_effector.translation(), report.effector_point());
    loop.contact_out.write(report, effector.header().stamp_ns());
  }

  /// The boxes' reactions to hx_world (world frame), an empty list for none,
  /// so that the world stops applying this platform's force at once.
  static void write_reactions(PlatformLoop& loop, const hx::EffectorState& effector) {
    hx::ObjectWrench& out = loop.object_wrench;
    out.effector_seq(effector.header().seq());
    out.objects_step(loop.world.message.step());
    out.forces().resize(loop.reactions.count);
    for (std::size_t c = 0; c < loop.reactions.count; ++c) {
      const hx::scene::BoxReaction& r = loop.reactions.contacts[c];
      hx::ObjectForce& f = out.forces()[c];
      f.object_index(static_cast<uint32_t>(r.object_index));
      to_msg(r.force_n, f.force_n());
      to_msg(r.point_m, f.point_m());
    }
    loop.object_wrench_out->write(out, effector.header().stamp_ns());
  }

  const ServiceConfig config_;
  const int64_t world_timeout_ns_;
  std::shared_ptr<const hx::scene::SceneModel> model_;
  std::shared_ptr<const hx::scene::CurveScene> curve_scene_;
  std::shared_ptr<const hx::scene::ContactScene> contact_scene_;
  hx::Output<hx::SceneInfoPubSubType>& info_out_;
  QueryTimes times_;
  // One loop per device, each on its own strand (deques: a loop's address,
  // held by its handlers, never moves).
  std::deque<GloveLoop> gloves_;
  std::deque<PlatformLoop> platforms_;
};

}  // namespace

int main(int argc, char** argv) {
  return hx::run_component<SceneService>(
      argc, argv,
      {"scene_service",
       "hx_scene_service: Embree curve queries for the glove, FCL haptics for the platform, each answered\n"
       "as its input arrives (hx/lookup/{glove}/frames -> hx/scene/{glove}/curve_hits, hx/cable/{platform}/effector ->\n"
       "hx/cable/{platform}/wrench_request).",
       0.0, hx::kControlPriority});  // its devices: --gloves and --platforms (lists), not --glove / --platform
}
