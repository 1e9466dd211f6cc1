// hx_scene_service — the scene collision service.
//
// Reads                                   Writes
//   hx/lookup/{glove}/tables   latched              hx/scene/info            latched, once loaded
//   hx/lookup/{glove}/frames   control_slow, 30 Hz  hx/scene/{glove}/curve_hits      control_slow, per frame
//   hx/cable/{platform}/effector  control_fast, 1 kHz  hx/cable/{platform}/wrench_request  control_fast, per effector (echoes its seq)
//   hx/frames/static   latched              hx/scene/{platform}/effector_contact control_fast, effector_contact_rate_hz (100 Hz)
//                                           hx/diagnostics/status    1 Hz
//
// Driven by its inputs, in two strands so that neither loop waits for the
// other: each CurveFrames sample is answered on arrival (Embree first hit
// along each finger's curve, plus a god-object proxy per fingertip), and
// each EffectorState on arrival with the platform's haptic wrench (FCL god
// object + spring-damper), echoing its seq. The scene is loaded once, before
// DDS starts, with progress on stderr; a bad scene file ends the service
// with a non-zero exit, never a half scene.
//
// Frames (docs/frames.md): the effector pose comes in the platform's frame;
// world_from_platform is read from hx/frames/static (hx_frames), never
// configured here. Until it arrives no estimate is answered (counted in
// effector_without_frames; the solver renders no force meanwhile). The
// wrench is computed in the world and sent in the platform's frame.
#include <spdlog/spdlog.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <thread>
#include <vector>

#include "hx/core/component.h"
#include "hx/core/config_path.h"
#include "hx/core/frame_messages.h"
#include "hx/core/msg_eigen.h"
#include "hx/scene/contact.h"
#include "hx/scene/curve_query.h"
#include "hx/scene/scene_model.h"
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

class SceneService final : public hx::Component {
 public:
  struct Options {
    std::string config_file = hx::default_config_path("scenes/service.yaml");
    std::string scene_override;
  };
  struct Config {
    ServiceConfig service;
    std::shared_ptr<hx::scene::SceneModel> model;
    // Built here, before the node takes its SCHED_FIFO priority: the BVH
    // build (0.7 s of two threads for the paper-scale lab) at the solver's
    // priority kept it off both cores, and the cable gateway saw no command
    // for 529 ms while the scene started. Embree's worker threads start
    // here too, under normal scheduling; queries run on the caller's thread.
    std::shared_ptr<hx::scene::CurveScene> curve_scene;
    std::shared_ptr<hx::scene::ContactScene> contact_scene;
    double load_seconds = 0.0;
  };
  static void add_options(CLI::App& app, Options& o) {
    app.add_option("--config", o.config_file, "Service configuration (YAML)")->capture_default_str();
    app.add_option("--scene", o.scene_override, "Scene file (YAML), overriding the one the configuration names");
  }
  static Config configure(const Options& o, hx::NodeOptions&) {
    Config c;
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
        model_(config.model),
        curve_scene_(config.curve_scene),
        contact_scene_(config.contact_scene),
        glove_(add_strand()),
        platform_(add_strand()),
        hits_out_(output(hx::topics::kCurveHits)),
        wrench_out_(output(hx::topics::kWrenchRequest)),
        contact_out_(output(hx::topics::kEffectorContact)),
        info_out_(output(hx::topics::kSceneInfo)),
        curve_latency_(node.histogram("curve_query")),
        proxy_latency_(node.histogram("finger_proxies")),
        haptic_latency_(node.histogram("haptics")),
        answered_metric_(node.counter("frames_answered")),
        without_frames_metric_(node.counter("effector_without_frames")),
        workspace_(256) {
    node.gauge("load_s").set(config.load_seconds);
    node.gauge("triangles").set(static_cast<double>(model_->triangle_count()));
    spdlog::info("scene '{}' ready in {:.2f} s: {} triangles, {} colliders ({} near the workspace for contact)",
                 model_->name, config.load_seconds, model_->triangle_count(), model_->colliders.size(),
                 contact_scene_->modelled_collider_count());
    publish_scene_info(node, info_out_, *model_, config.load_seconds);
    hx::InputOptions tables;
    tables.strand = &glove_;
    tables.newest_only = true;
    input(hx::topics::kLookupTables, [this](const hx::LookupTables& t, const hx::Received&) { on_tables(t); }, tables);
    hx::InputOptions frames;
    frames.strand = &glove_;
    input(hx::topics::kCurveFrames, [this](const hx::CurveFrames& f, const hx::Received&) { on_frames(f); }, frames);
    hx::InputOptions effector;
    effector.strand = &platform_;
    effector.counts_as_cycle = true;
    input(hx::topics::kCableEffector, [this](const hx::EffectorState& e, const hx::Received& r) { on_effector(e, r); },
          effector);
    hx::InputOptions tree;
    tree.strand = &platform_;
    tree.newest_only = true;
    input(hx::topics::kFramesStatic, [this](const hx::FrameTransforms& t, const hx::Received&) { on_frame_tree(t); },
          tree);
  }

 private:
  // ---- the glove strand
  void on_tables(const hx::LookupTables& tables) {  // latched, on change: may allocate and log
    for (int f = 0; f < kFingerCount; ++f) {
      curves_.points[f].clear();
      for (const hx::Vector3& v : tables.curves()[f].points()) curves_.points[f].push_back(to_eigen(v));
    }
    curves_.model_version = tables.model_version();
    curves_.valid = true;
    spdlog::info("lookup tables version {} received ({} points per curve)", curves_.model_version,
                 curves_.points[1].size());
  }

  void on_frames(const hx::CurveFrames& frames) {
    if (!curves_.valid) return;  // frames before tables: nothing to cast yet
    const auto& materials = curve_scene_->model().materials;
    const int64_t start = hx::monotonic_ns();
    for (int f = 0; f < kFingerCount; ++f) {
      views_[f].local_points = curves_.points[f].data();
      views_[f].point_count = curves_.points[f].size();
      views_[f].world_from_curve = to_isometry(frames.world_from_curve()[f]);
    }
    hx::scene::query_curves(*curve_scene_, views_, workspace_, results_);
    const int64_t query_ns = hx::monotonic_ns() - start;
    curve_latency_.record(query_ns);
    for (int f = 0; f < kFingerCount; ++f) {
      hx::CurveHit& out = hits_.fingers()[f];
      const hx::scene::CurveHit& r = results_[f];
      hx::hand::to_message(r, out);
      out.stiffness(r.hit && r.material_id >= 0 ? materials[r.material_id].glove_stiffness : 0.0);
      // The fingertip's god-object proxy, for the lookup service's god-object
      // mode (when asked for: about 90 us a finger in contact).
      if (frames.proxies_wanted()) {
        const Eigen::Vector3d goal = to_eigen(frames.fingertip_world()[f]);
        const Eigen::Vector3d proxy = hx::scene::update_god_object(*contact_scene_, config_.fingertip_proxy, goal,
                                                                   finger_workspace_, proxies_[f]);
        out.proxy_valid(proxies_[f].initialized);
        to_msg(proxy, out.proxy_point());
      } else {
        proxies_[f] = hx::scene::GodObject{};  // restarts at the fingertip when asked for again
        out.proxy_valid(false);
        to_msg(Eigen::Vector3d::Zero(), out.proxy_point());
      }
    }
    proxy_latency_.record(hx::monotonic_ns() - start - query_ns);
    hits_.frame_seq(frames.header().seq());
    hits_.frame_stamp_ns(frames.header().stamp_ns());
    hits_.query_ns(query_ns);
    hits_out_.write(hits_);
    answered_metric_.increment();
  }

  // ---- the platform strand
  void on_frame_tree(const hx::FrameTransforms& message) {  // latched, on change: may allocate and log
    try {
      const hx::FrameTree tree = hx::from_message(message);
      const Eigen::Isometry3d world_from_platform = tree.get(hx::frames::kWorld, hx::frames::platform(devices()));
      const Eigen::Vector3d p = world_from_platform.translation();
      spdlog::info("frames from {}: world_from_platform position [{:.4f}, {:.4f}, {:.4f}] m",
                   message.header().source().to_string(), p.x(), p.y(), p.z());
      if (!config_.contact_region.contains(p))
        spdlog::warn("the platform's origin [{:.3f}, {:.3f}, {:.3f}] is outside contact_region_m: no contact is "
                     "modelled there",
                     p.x(), p.y(), p.z());
      world_from_platform_ = world_from_platform;
    } catch (const std::exception& e) {
      node().report_error(std::string("hx/frames/static: ") + e.what());  // the previous tree stays
    }
  }

  void on_effector(const hx::EffectorState& effector, const hx::Received& received) {
    if (effector.status() != hx::KINEMATICS_OK) return;
    if (!world_from_platform_) {
      without_frames_metric_.increment();
      return;  // no world_from_platform yet: nothing to place the effector in the scene with
    }
    const int64_t start = hx::monotonic_ns();
    const Eigen::Matrix3d world_r_platform = world_from_platform_->linear();
    sample_.world_from_effector = *world_from_platform_ * to_isometry(effector.platform_from_effector());
    sample_.linear_velocity_m_per_s = world_r_platform * to_eigen(effector.linear_velocity());
    const hx::scene::Wrench7 w =
        hx::scene::render_haptic_wrench(*contact_scene_, config_.haptics, sample_, effector_workspace_, god_object_);
    // Computed in the world, about the effector origin; sent in the
    // platform's frame, where the solver maps it onto the strings.
    wrench_.effector_seq(effector.header().seq());
    to_msg(world_r_platform.transpose() * w.head<3>(), wrench_.force_n());
    to_msg(world_r_platform.transpose() * w.segment<3>(3), wrench_.moment_nm());
    wrench_.grasp_force_n(w[6]);
    wrench_.grasp_enabled(true);
    wrench_out_.write(wrench_, effector.header().stamp_ns());  // the answer first, the contact report after
    haptic_latency_.record(hx::monotonic_ns() - start);
    if (received.receive_ns - last_contact_ns_ < config_.effector_contact_period_ns) return;
    last_contact_ns_ = received.receive_ns;
    hx::scene::effector_contact(*contact_scene_, config_.effector_shape, sample_.world_from_effector, 0.1,
                                effector_workspace_, contact_);
    contact_sample_.effector_seq(effector.header().seq());
    contact_sample_.in_contact(contact_.in_contact);
    to_msg(contact_.world_point, contact_sample_.point());
    to_msg(contact_.world_normal, contact_sample_.normal());
    contact_sample_.penetration_m(contact_.penetration_depth_m);
    contact_sample_.distance_m(contact_.closest_distance_m);
    contact_sample_.material_id(contact_.material_id >= 0 ? static_cast<uint32_t>(contact_.material_id) : 0);
    to_msg(sample_.world_from_effector.translation(), contact_sample_.effector_point());
    contact_out_.write(contact_sample_, effector.header().stamp_ns());
  }

  const ServiceConfig config_;
  std::shared_ptr<const hx::scene::SceneModel> model_;
  std::shared_ptr<const hx::scene::CurveScene> curve_scene_;
  std::shared_ptr<const hx::scene::ContactScene> contact_scene_;
  hx::Strand& glove_;
  hx::Strand& platform_;
  hx::Output<hx::CurveHitsPubSubType>& hits_out_;
  hx::Output<hx::WrenchRequestPubSubType>& wrench_out_;
  hx::Output<hx::EffectorContactPubSubType>& contact_out_;
  hx::Output<hx::SceneInfoPubSubType>& info_out_;
  hx::DurationHistogram& curve_latency_;
  hx::DurationHistogram& proxy_latency_;
  hx::DurationHistogram& haptic_latency_;
  hx::Counter& answered_metric_;
  hx::Counter& without_frames_metric_;
  // The glove strand's.
  CurveSet curves_;
  hx::scene::CurveQueryWorkspace workspace_;
  hx::scene::ContactWorkspace finger_workspace_;
  std::array<hx::scene::GodObject, kFingerCount> proxies_{};
  std::array<hx::scene::CurveView, kFingerCount> views_{};
  std::array<hx::scene::CurveHit, kFingerCount> results_{};
  hx::CurveHits hits_;
  // The platform strand's.
  hx::scene::ContactWorkspace effector_workspace_;
  hx::scene::GodObject god_object_;
  hx::scene::EffectorSample sample_;
  hx::scene::EffectorContact contact_;
  hx::WrenchRequest wrench_;
  hx::EffectorContact contact_sample_;
  int64_t last_contact_ns_ = 0;
  std::optional<Eigen::Isometry3d> world_from_platform_;  // hx/frames/static
};

}  // namespace

int main(int argc, char** argv) {
  return hx::run_component<SceneService>(
      argc, argv,
      {"scene_service",
       "hx_scene_service: Embree curve queries for the glove, FCL haptics for the platform, each answered\n"
       "as its input arrives (hx/lookup/{glove}/frames -> hx/scene/{glove}/curve_hits, hx/cable/{platform}/effector ->\n"
       "hx/cable/{platform}/wrench_request).",
       0.0, hx::kControlPriority, "", hx::kServesGlove | hx::kServesPlatform});
}
