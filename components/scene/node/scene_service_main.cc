// hx_scene_service — the scene collision service.
//
// Reads                                   Writes
//   hx/lookup/tables   latched              hx/scene/info            latched, once loaded
//   hx/lookup/frames   control_slow, 30 Hz  hx/scene/curve_hits      control_slow, per frame
//   hx/cable/effector  control_fast, 1 kHz  hx/scene/effector_contact control_fast, 1 kHz
//                                           hx/cable/wrench_request  control_fast, 1 kHz
//                                           hx/diagnostics/status    1 Hz
//
// Two threads: the curve thread answers each CurveFrames sample (Embree first
// hit along each finger's curve, plus a god-object proxy per fingertip); the
// 1 kHz loop renders the platform's haptic wrench (FCL god object +
// spring-damper). The scene is loaded once, with progress on stderr; a bad
// scene file ends the service with a non-zero exit, never a half scene.
#include <spdlog/spdlog.h>

#include <array>
#include <cstdio>
#include <thread>
#include <vector>

#include "hx/core/clock.h"
#include "hx/core/config.h"
#include "hx/core/loop.h"
#include "hx/core/msg_eigen.h"
#include "hx/core/node.h"
#include "hx/core/stop.h"
#include "hx/core/topic_io.h"
#include "hx/cablePubSubTypes.h"
#include "hx/lookupPubSubTypes.h"
#include "hx/scene/contact.h"
#include "hx/scene/curve_query.h"
#include "hx/scene/scene_model.h"
#include "hx/scenePubSubTypes.h"

#ifndef HX_CONFIG_DIR
#define HX_CONFIG_DIR "config"
#endif

namespace {

using hx::scene::kFingerCount;

struct ServiceConfig {
  std::string scene_file;
  Eigen::Vector3d world_from_platform_translation = Eigen::Vector3d::Zero();
  double reachable_half_extent_m = 0.6;
  hx::scene::GodObjectOptions fingertip_proxy;
  hx::scene::HapticParameters haptics;
  hx::scene::EffectorShape effector_shape;
};

std::string resolve_relative(const std::string& base_file, const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  const std::size_t slash = base_file.rfind('/');
  return slash == std::string::npos ? path : base_file.substr(0, slash + 1) + path;
}

ServiceConfig load_service_config(const std::string& file, const std::string& scene_override) {
  const hx::ConfigNode root = hx::load_config(file);
  root.expect_only_keys({"scene", "world_from_platform_translation_m", "reachable_half_extent_m", "fingertip_proxy",
                         "haptics", "effector"});
  ServiceConfig c;
  c.scene_file = scene_override.empty() ? resolve_relative(file, root.get<std::string>("scene")) : scene_override;
  const std::vector<double> t = root.get_vector("world_from_platform_translation_m", 3);
  c.world_from_platform_translation = Eigen::Vector3d(t[0], t[1], t[2]);
  c.reachable_half_extent_m = root.get_in_range<double>("reachable_half_extent_m", 0.05, 10.0);
  const hx::ConfigNode proxy = root.child("fingertip_proxy");
  proxy.expect_only_keys({"radius_m"});
  c.fingertip_proxy.radius_m = proxy.get_in_range<double>("radius_m", 0.001, 0.05);
  const hx::ConfigNode haptics = root.child("haptics");
  haptics.expect_only_keys({"proxy_radius_m", "stiffness_n_per_m_per_a", "damping_n_s_per_m", "force_limit_n"});
  c.haptics.proxy.radius_m = haptics.get_in_range<double>("proxy_radius_m", 0.001, 0.2);
  c.haptics.stiffness_n_per_m_per_a = haptics.get_in_range<double>("stiffness_n_per_m_per_a", 0.0, 1e5);
  c.haptics.damping_n_s_per_m = haptics.get_in_range<double>("damping_n_s_per_m", 0.0, 1e3);
  c.haptics.force_limit_n = haptics.get_in_range<double>("force_limit_n", 0.0, 200.0);
  c.effector_shape.radius_m = c.haptics.proxy.radius_m;
  return c;
}

using hx::to_eigen;
using hx::to_isometry;
using hx::to_msg;

// The lookup curves (latched), copied once per model version.
struct CurveSet {
  uint64_t model_version = 0;
  bool valid = false;
  std::array<std::vector<Eigen::Vector3d>, kFingerCount> points;
};

void curve_thread_main(hx::NodeRuntime& node, const hx::scene::CurveScene& curve_scene,
                       const hx::scene::ContactScene& contact_scene, const ServiceConfig& config,
                       hx::DurationHistogram& latency, hx::DurationHistogram& proxy_latency) {
  hx::Participant& p = node.participant();
  hx::Wakeup wakeup;
  hx::Reader<hx::LookupTablesPubSubType> tables_in(p, "hx/lookup/tables", "latched", &wakeup);
  hx::Reader<hx::CurveFramesPubSubType> frames_in(p, "hx/lookup/frames", "control_slow", &wakeup,
                                                  node.input_deadline_sink());
  hx::Writer<hx::CurveHitsPubSubType> hits_out(p, "hx/scene/curve_hits", "control_slow", node.name());
  const auto& materials = curve_scene.model().materials;
  hx::LookupTables tables;
  hx::CurveFrames frames;
  hx::CurveHits hits;
  CurveSet curves;
  hx::scene::CurveQueryWorkspace workspace(256);
  hx::scene::ContactWorkspace contact_workspace;
  std::array<hx::scene::GodObject, kFingerCount> proxies{};
  std::array<hx::scene::CurveView, kFingerCount> views{};
  std::array<hx::scene::CurveHit, kFingerCount> results{};
  uint64_t frames_answered = 0;
  std::atomic<double>& answered_metric = node.metric("frames_answered");
  while (!node.stop_requested()) {
    wakeup.wait_for(std::chrono::milliseconds(50));
    if (tables_in.take_latest(tables)) {
      for (int f = 0; f < kFingerCount; ++f) {
        curves.points[f].clear();
        for (const hx::Vector3& v : tables.curves()[f].points()) curves.points[f].push_back(to_eigen(v));
      }
      curves.model_version = tables.model_version();
      curves.valid = true;
      spdlog::info("lookup tables version {} received ({} points per curve)", curves.model_version,
                   curves.points[1].size());
    }
    while (frames_in.take_next(frames)) {
      if (!curves.valid) continue;  // frames before tables: nothing to cast yet
      const int64_t start = hx::monotonic_ns();
      for (int f = 0; f < kFingerCount; ++f) {
        views[f].local_points = curves.points[f].data();
        views[f].point_count = curves.points[f].size();
        views[f].world_from_curve = to_isometry(frames.world_from_curve()[f]);
      }
      hx::scene::query_curves(curve_scene, views, workspace, results);
      const int64_t query_ns = hx::monotonic_ns() - start;
      latency.record(query_ns);
      for (int f = 0; f < kFingerCount; ++f) {
        hx::CurveHit& out = hits.fingers()[f];
        const hx::scene::CurveHit& r = results[f];
        out.hit(r.hit);
        out.segment(r.hit ? static_cast<uint32_t>(r.segment_index) : 0);
        out.fraction(r.hit ? r.fraction : 0.0);
        to_msg(r.world_point, out.point());
        to_msg(r.world_normal, out.normal());
        out.material_id(r.hit && r.material_id >= 0 ? static_cast<uint32_t>(r.material_id) : 0);
        out.stiffness(r.hit && r.material_id >= 0 ? materials[r.material_id].glove_stiffness : 0.0);
        out.collider(r.hit && r.collider_id >= 0 ? static_cast<uint32_t>(r.collider_id) : 0);
        // The fingertip's god-object proxy, for the lookup service's god-object mode.
        const Eigen::Vector3d goal = to_eigen(frames.fingertip_world()[f]);
        const Eigen::Vector3d proxy =
            hx::scene::update_god_object(contact_scene, config.fingertip_proxy, goal, contact_workspace, proxies[f]);
        out.proxy_valid(proxies[f].initialized);
        to_msg(proxy, out.proxy_point());
      }
      proxy_latency.record(hx::monotonic_ns() - start - query_ns);
      hits.frame_seq(frames.header().seq());
      hits.frame_stamp_ns(frames.header().stamp_ns());
      hits.query_ns(query_ns);
      hits_out.write(hits);
      answered_metric.store(static_cast<double>(++frames_answered));
    }
  }
}

void publish_scene_info(hx::NodeRuntime& node, hx::Writer<hx::SceneInfoPubSubType>& writer,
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hx_scene_service: Embree curve queries for the glove, FCL haptics for the platform"};
  hx::NodeOptions node_options;
  node_options.name = "scene_service";
  node_options.rate_hz = 1000.0;
  hx::add_node_options(app, node_options);
  std::string config_file = std::string(HX_CONFIG_DIR) + "/scenes/service.yaml";
  std::string scene_override;
  app.add_option("--config", config_file, "Service configuration (YAML)")->capture_default_str();
  app.add_option("--scene", scene_override, "Scene file (YAML), overriding the one the configuration names");
  CLI11_PARSE(app, argc, argv);

  hx::run_node_main("hx_scene_service", [&]() -> int {
    const ServiceConfig config = load_service_config(config_file, scene_override);
    hx::NodeRuntime node(node_options);
    hx::DurationHistogram& curve_latency = node.histogram("curve_query");
    hx::DurationHistogram& proxy_latency = node.histogram("finger_proxies");
    hx::DurationHistogram& haptic_latency = node.histogram("haptics");
    std::atomic<double>& load_metric = node.metric("load_s");
    std::atomic<double>& triangles_metric = node.metric("triangles");
    hx::Writer<hx::SceneInfoPubSubType> info_out(node.participant(), "hx/scene/info", "latched", node.name());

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
    hx::scene::SceneModel model = hx::scene::load_scene(config.scene_file, progress);
    if (node.stop_requested()) return 0;
    hx::scene::CurveScene curve_scene(model);
    const Eigen::Vector3d half = Eigen::Vector3d::Constant(config.reachable_half_extent_m);
    Eigen::AlignedBox3d reachable(-half, half);
    reachable.extend(Eigen::AlignedBox3d(config.world_from_platform_translation - half,
                                         config.world_from_platform_translation + half));
    hx::scene::ContactScene contact_scene(model, reachable);
    const double load_seconds = (hx::monotonic_ns() - load_start) * 1e-9;
    load_metric.store(load_seconds);
    triangles_metric.store(static_cast<double>(model.triangle_count()));
    spdlog::info("scene '{}' ready in {:.2f} s: {} triangles, {} colliders ({} near the workspace for contact)",
                 model.name, load_seconds, model.triangle_count(), model.colliders.size(),
                 contact_scene.modelled_collider_count());
    publish_scene_info(node, info_out, model, load_seconds);

    std::thread curve_thread(curve_thread_main, std::ref(node), std::cref(curve_scene), std::cref(contact_scene),
                             std::cref(config), std::ref(curve_latency), std::ref(proxy_latency));

    // The 1 kHz platform haptics loop.
    hx::Participant& p = node.participant();
    hx::Reader<hx::EffectorStatePubSubType> effector_in(p, "hx/cable/effector", "control_fast", nullptr,
                                                        node.input_deadline_sink());
    hx::Writer<hx::WrenchRequestPubSubType> wrench_out(p, "hx/cable/wrench_request", "control_fast", node.name());
    hx::Writer<hx::EffectorContactPubSubType> contact_out(p, "hx/scene/effector_contact", "control_fast", node.name());
    hx::EffectorState effector;
    hx::WrenchRequest wrench;
    hx::EffectorContact contact_sample;
    hx::scene::ContactWorkspace workspace;
    hx::scene::GodObject god_object;
    hx::scene::EffectorSample sample;
    hx::scene::EffectorContact contact;
    bool have_effector = false;
    node.set_state(hx::NodeState::kRunning);
    hx::FixedRateLoop loop(node.period_ns(), node.loop_statistics());
    while (loop.wait_next(node.stop_flag())) {
      if (effector_in.take_latest(effector) && effector.status() == hx::KINEMATICS_OK) have_effector = true;
      if (!have_effector) continue;
      const int64_t start = hx::monotonic_ns();
      sample.world_from_effector = to_isometry(effector.world_from_effector());
      sample.world_from_effector.translation() += config.world_from_platform_translation;
      sample.linear_velocity_m_per_s = to_eigen(effector.linear_velocity());
      const hx::scene::Wrench7 w =
          hx::scene::render_haptic_wrench(contact_scene, config.haptics, sample, workspace, god_object);
      hx::scene::effector_contact(contact_scene, config.effector_shape, sample.world_from_effector, 0.1, workspace,
                                  contact);
      haptic_latency.record(hx::monotonic_ns() - start);
      // The platform frame is the world translated: forces and moments about
      // the effector origin are the same in both.
      wrench.effector_seq(effector.header().seq());
      to_msg(w.head<3>(), wrench.force_n());
      to_msg(w.segment<3>(3), wrench.moment_nm());
      wrench.grasp_force_n(w[6]);
      wrench.grasp_enabled(true);
      wrench_out.write(wrench);
      contact_sample.effector_seq(effector.header().seq());
      contact_sample.in_contact(contact.in_contact);
      to_msg(contact.world_point, contact_sample.point());
      to_msg(contact.world_normal, contact_sample.normal());
      contact_sample.penetration_m(contact.penetration_depth_m);
      contact_sample.distance_m(contact.closest_distance_m);
      contact_sample.material_id(contact.material_id >= 0 ? static_cast<uint32_t>(contact.material_id) : 0);
      contact_out.write(contact_sample);
    }
    curve_thread.join();
    return 0;
  });
}
