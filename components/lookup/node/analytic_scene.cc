// hx_analytic_scene — TEST / DEMO STAND-IN for the scene service: casts the
// glove's lookup curves against an analytic world (boxes and half-spaces with
// materials, config/scenes/analytic_book.yaml) instead of the Embree scene.
// The real scene service replaces it behind the same topics.
//
// Reads
//   hx/lookup/tables      LookupTables latched       (tables must arrive before any frame is answered)
//   hx/lookup/frames      CurveFrames  control_slow  30 Hz; each is answered at once
// Writes
//   hx/scene/curve_hits   CurveHits    control_slow  one per frame: echoes frame_seq / frame_stamp_ns,
//                                                    query_ns; per finger the first hit along the curve
//                                                    (segment, fraction, point, normal, material_id,
//                                                    stiffness) and the god-object proxy
//   hx/scene/info         SceneInfo    latched       at start-up
//   hx/diagnostics/status ComponentStatus 1 Hz: query_p50_us / query_p99_us, frames_answered
//
// God-object proxy (proxy_valid always, as the scene service): the closest
// surface point to CurveFrames.fingertip_world (AnalyticWorld::closest_surface)
// while the fingertip is inside a solid or within --contact-margin of its
// surface, else the fingertip itself (free space).
#include <spdlog/spdlog.h>

#include <cstdio>
#include <limits>
#include <optional>
#include <string>

#include "hx/core/clock.h"
#include "hx/core/node.h"
#include "hx/core/stop.h"
#include "hx/core/topic_io.h"
#include "hx/lookup/analytic_world.h"
#include "lookup_messages.h"

namespace {

namespace lookup = hx::lookup;
constexpr int kFingers = hx::hand::kFingerCount;

void fill_info(const lookup::AnalyticScene& scene, const std::string& path, double load_seconds, hx::SceneInfo& info) {
  info.name(scene.name + " (analytic stand-in: " + path.substr(path.size() > 80 ? path.size() - 80 : 0) + ")");
  info.mesh_count(0);
  info.collider_count(static_cast<uint32_t>(scene.world.boxes.size() + scene.world.half_spaces.size()));
  info.triangle_count(12 * scene.world.boxes.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const lookup::BoxSolid& box : scene.world.boxes) {
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d local((corner & 1 ? 1 : -1) * box.half_extents_m.x(),
                                  (corner & 2 ? 1 : -1) * box.half_extents_m.y(),
                                  (corner & 4 ? 1 : -1) * box.half_extents_m.z());
      const Eigen::Vector3d w = box.world_from_box * local;
      lo = lo.cwiseMin(w);
      hi = hi.cwiseMax(w);
    }
  }
  if (scene.world.boxes.empty()) lo = hi = Eigen::Vector3d::Zero();
  hx::to_msg(lo, info.bounds_min());
  hx::to_msg(hi, info.bounds_max());
  info.materials().clear();
  for (const lookup::AnalyticMaterial& m : scene.materials) {
    hx::Material material;
    material.name(m.name.substr(0, 32));
    material.stiffness(m.stiffness);
    material.friction(m.friction);
    info.materials().push_back(material);
  }
  info.load_seconds(load_seconds);
}

int run(hx::NodeRuntime& node, const lookup::AnalyticScene& scene, const std::string& scene_path,
        double load_seconds, double contact_margin_m) {
  hx::Participant& p = node.participant();
  hx::Wakeup wakeup;
  hx::Reader<hx::LookupTablesPubSubType> tables_in(p, "hx/lookup/tables", "latched", &wakeup);
  hx::Reader<hx::CurveFramesPubSubType> frames_in(p, "hx/lookup/frames", "control_slow", &wakeup,
                                                  node.input_deadline_sink());
  hx::Writer<hx::CurveHitsPubSubType> hits_out(p, "hx/scene/curve_hits", "control_slow", node.name());
  hx::Writer<hx::SceneInfoPubSubType> info_out(p, "hx/scene/info", "latched", node.name());
  hx::DurationHistogram& query_time = node.histogram("query");
  std::atomic<double>& answered_metric = node.metric("frames_answered");
  std::atomic<double>& stale_metric = node.metric("frames_for_other_tables");
  std::atomic<double>& no_tables_metric = node.metric("frames_without_tables");

  hx::SceneInfo info;
  fill_info(scene, scene_path, load_seconds, info);
  info_out.write(info);

  std::optional<lookup::LookupTables> tables;
  hx::LookupTables tables_message;
  hx::CurveFrames frames;
  hx::CurveHits out;
  lookup::CurveFrames world_from_curve;
  lookup::CurveHits hits;
  uint64_t answered = 0, other_tables = 0, without_tables = 0;
  node.set_state(hx::NodeState::kRunning);
  while (!node.stop_requested()) {
    wakeup.wait_for(std::chrono::milliseconds(20));
    if (tables_in.take_latest(tables_message)) {
      try {
        tables = lookup::from_message(tables_message);
        spdlog::info("tables version {:016x}: {} samples per finger", tables->version, tables->options.samples);
      } catch (const std::exception& e) {
        node.report_error(e.what());
        tables.reset();
      }
    }
    while (frames_in.take_next(frames)) {
      if (!tables) {
        if (without_tables++ % 30 == 0) spdlog::warn("hx/lookup/frames without hx/lookup/tables: not answered");
        continue;
      }
      if (frames.model_version() != tables->version) {
        ++other_tables;
        continue;
      }
      const int64_t start = hx::monotonic_ns();
      for (int f = 0; f < kFingers; ++f) world_from_curve[static_cast<std::size_t>(f)] = hx::to_isometry(frames.world_from_curve()[static_cast<std::size_t>(f)]);
      scene.world.cast_curves(*tables, world_from_curve, hits);
      for (int f = 0; f < kFingers; ++f) {
        const auto fs = static_cast<std::size_t>(f);
        hx::CurveHit& h = out.fingers()[fs];
        const lookup::CurveHit& hit = hits[fs];
        h.hit(hit.hit);
        h.segment(static_cast<uint32_t>(hit.segment));
        h.fraction(hit.fraction);
        hx::to_msg(hit.point_world, h.point());
        hx::to_msg(hit.normal_world, h.normal());
        const int material = hit.hit ? hit.material_id : -1;
        const bool known = material >= 0 && material < static_cast<int>(scene.materials.size());
        h.material_id(known ? static_cast<uint32_t>(material) : 0u);
        h.stiffness(known ? scene.materials[static_cast<std::size_t>(material)].stiffness : 0.0);
        h.collider(0);
        const Eigen::Vector3d tip = hx::to_eigen(frames.fingertip_world()[fs]);
        const lookup::SurfaceQuery surface = scene.world.closest_surface(tip);
        const bool contact = surface.material_id >= 0 && (surface.inside || surface.distance_m <= contact_margin_m);
        h.proxy_valid(true);
        hx::to_msg(contact ? surface.surface_point_world : tip, h.proxy_point());
        if (contact && !hit.hit) {  // god-object contact without a curve hit: report its material
          h.material_id(static_cast<uint32_t>(surface.material_id));
          h.stiffness(scene.materials[static_cast<std::size_t>(surface.material_id)].stiffness);
        }
      }
      const int64_t query_ns = hx::monotonic_ns() - start;
      query_time.record(query_ns);
      out.frame_seq(frames.header().seq());
      out.frame_stamp_ns(frames.header().stamp_ns());
      out.query_ns(query_ns);
      hits_out.write(out);
      ++answered;
    }
    answered_metric.store(static_cast<double>(answered));
    stale_metric.store(static_cast<double>(other_tables));
    no_tables_metric.store(static_cast<double>(without_tables));
  }
  spdlog::info("analytic scene: answered {} frames", answered);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "hx_analytic_scene: TEST/DEMO STAND-IN for the scene service. Answers hx/lookup/frames with\n"
      "hx/scene/curve_hits cast against an analytic world (boxes, half-spaces) from YAML. Example:\n"
      "  hx_analytic_scene --scene config/scenes/analytic_book.yaml"};
  hx::NodeOptions node_options;
  node_options.name = "analytic_scene";
  std::string scene_path = std::string(HX_SOURCE_DIR) + "/config/scenes/analytic_book.yaml";
  double contact_margin_m = 0.0;
  hx::add_node_options(app, node_options);
  app.add_option("--scene", scene_path, "Analytic scene YAML (materials, boxes, half_spaces)")->capture_default_str();
  app.add_option("--contact-margin", contact_margin_m, "Hold the god-object proxy on a surface the fingertip is within this distance (m) of")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.05));
  CLI11_PARSE(app, argc, argv);
  int code = 0;
  try {
    const int64_t start = hx::monotonic_ns();
    const lookup::AnalyticScene scene = lookup::load_analytic_scene_file(scene_path);
    const double load_seconds = (hx::monotonic_ns() - start) * 1e-9;
    hx::NodeRuntime node(node_options);
    spdlog::info("analytic scene '{}': {} boxes, {} half-spaces, {} materials", scene.name, scene.world.boxes.size(),
                 scene.world.half_spaces.size(), scene.materials.size());
    code = run(node, scene, scene_path, load_seconds, contact_margin_m);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hx_analytic_scene: %s\n", e.what());
    code = 2;
  }
  hx::exit_process(code);
}
