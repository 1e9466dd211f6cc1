// hx_analytic_scene — TEST / DEMO STAND-IN for the scene service: casts the
// glove's lookup curves against an analytic world (boxes and half-spaces with
// materials, config/scenes/analytic_book.yaml) instead of the Embree scene.
// The real scene service replaces it behind the same topics.
//
// Reads
//   hx/lookup/{glove}/tables      LookupTables latched       (tables must arrive before any frame is answered)
//   hx/lookup/{glove}/frames      CurveFrames  control_slow  one per glove state; each is answered inside its arrival
// Writes
//   hx/scene/{glove}/curve_hits   CurveHits    control_slow  one per frame: echoes frame_seq / frame_stamp_ns,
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
//
// --answer-delay-ms holds each answer that long after its frame arrived (a
// scene slower than the lookup's answer timeout, for tests of what the
// lookup and a replay do then); a frame arriving while one is held sends the
// held one first.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <limits>
#include <optional>
#include <string>

#include "hx/core/component.h"
#include "hx/core/config_path.h"
#include "hx/lookup/analytic_world.h"
#include "hx/hand/curve_hit_messages.h"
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

class AnalyticSceneNode final : public hx::Component {
 public:
  struct Options {
    std::string scene_path = hx::default_config_path("scenes/analytic_book.yaml");
    double contact_margin_m = 0.0;
    double answer_delay_ms = 0.0;
  };
  struct Config {
    lookup::AnalyticScene scene;
    std::string scene_path;
    double load_seconds;
    double contact_margin_m;
    int64_t answer_delay_ns;
  };
  static void add_options(hx::CommandLine& app, Options& o) {
    app.add_option("--scene", o.scene_path, "Analytic scene YAML (materials, boxes, half_spaces)")->capture_default_str();
    app.add_option("--contact-margin", o.contact_margin_m,
                   "Hold the god-object proxy on a surface the fingertip is within this distance (m) of")
        ->capture_default_str()
        ->range(0.0, 0.05);
    app.add_option("--answer-delay-ms", o.answer_delay_ms,
                   "Hold each answer this long after its frame arrived (a slow scene, for tests)")
        ->capture_default_str()
        ->range(0.0, 1000.0);
  }
  static Config configure(const Options& o, hx::NodeOptions&) {
    const int64_t start = hx::monotonic_ns();
    lookup::AnalyticScene scene = lookup::load_analytic_scene_file(o.scene_path);
    return Config{std::move(scene), o.scene_path, (hx::monotonic_ns() - start) * 1e-9, o.contact_margin_m,
                  static_cast<int64_t>(o.answer_delay_ms * 1e6)};
  }

  AnalyticSceneNode(hx::NodeRuntime& node, const Config& config)
      : Component(node),
        scene_(config.scene),
        contact_margin_m_(config.contact_margin_m),
        answer_delay_ns_(config.answer_delay_ns),
        hits_out_(output(hx::topics::kCurveHits)),
        delay_timer_(timer([this](int64_t) { send_held(); })),
        info_out_(output(hx::topics::kSceneInfo)),
        query_time_(node.histogram("query")),
        answered_metric_(node.counter("frames_answered")),
        stale_metric_(node.counter("frames_for_other_tables")),
        no_tables_metric_(node.counter("frames_without_tables")) {
    spdlog::info("analytic scene '{}': {} boxes, {} half-spaces, {} materials", scene_.name, scene_.world.boxes.size(),
                 scene_.world.half_spaces.size(), scene_.materials.size());
    hx::SceneInfo info;
    fill_info(scene_, config.scene_path, config.load_seconds, info);
    info_out_.write(info);
    hx::InputOptions newest;
    newest.newest_only = true;
    input(hx::topics::kLookupTables, [this](const hx::LookupTables& t, const hx::Received&) { on_tables(t); }, newest);
    hx::InputOptions trigger;
    trigger.counts_as_cycle = true;
    input(hx::topics::kCurveFrames, [this](const hx::CurveFrames& f, const hx::Received& r) { on_frames(f, r); },
          trigger);
  }

 private:
  void on_tables(const hx::LookupTables& message) {  // latched, on change: may allocate and log
    try {
      tables_ = lookup::from_message(message);
      spdlog::info("tables version {:016x}: {} samples per finger", tables_->version, tables_->options.samples);
    } catch (const std::exception& e) {
      node().report_error(e.what());
      tables_.reset();
    }
  }

  void on_frames(const hx::CurveFrames& frames, const hx::Received& received) {
    send_held();
    if (!tables_) {
      no_tables_metric_.increment();
      return;  // nothing to cast yet
    }
    if (frames.model_version() != tables_->version) {
      stale_metric_.increment();
      return;
    }
    const int64_t start = hx::monotonic_ns();
    for (int f = 0; f < kFingers; ++f)
      world_from_curve_[static_cast<std::size_t>(f)] = hx::to_isometry(frames.world_from_curve()[static_cast<std::size_t>(f)]);
    scene_.world.cast_curves(*tables_, world_from_curve_, hits_);
    for (int f = 0; f < kFingers; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      hx::CurveHit& h = out_.fingers()[fs];
      const lookup::CurveHit& hit = hits_[fs];
      const int material = hit.hit ? hit.material_id : -1;
      const bool known = material >= 0 && material < static_cast<int>(scene_.materials.size());
      hx::hand::to_message(hit, h);
      h.material_id(known ? static_cast<uint32_t>(material) : 0u);
      h.stiffness(known ? scene_.materials[static_cast<std::size_t>(material)].stiffness : 0.0);
      h.collider(0);
      const Eigen::Vector3d tip = hx::to_eigen(frames.fingertip_world()[fs]);
      const lookup::SurfaceQuery surface = scene_.world.closest_surface(tip);
      const bool contact = surface.material_id >= 0 && (surface.inside || surface.distance_m <= contact_margin_m_);
      h.proxy_valid(true);
      hx::to_msg(contact ? surface.surface_point_world : tip, h.proxy_point());
      if (contact && !hit.hit) {  // god-object contact without a curve hit: report its material
        h.material_id(static_cast<uint32_t>(surface.material_id));
        h.stiffness(scene_.materials[static_cast<std::size_t>(surface.material_id)].stiffness);
      }
    }
    const int64_t query_ns = hx::monotonic_ns() - start;
    query_time_.record(query_ns);
    out_.frame_seq(frames.header().seq());
    out_.frame_stamp_ns(frames.header().stamp_ns());
    out_.query_ns(query_ns);
    if (answer_delay_ns_ > 0) {
      held_ = true;
      delay_timer_.arm(received.receive_ns + answer_delay_ns_);
      return;
    }
    hits_out_.write(out_);
    answered_metric_.increment();
  }

  void send_held() {
    if (!held_) return;
    held_ = false;
    delay_timer_.cancel();
    hits_out_.write(out_);
    answered_metric_.increment();
  }

  const lookup::AnalyticScene scene_;
  const double contact_margin_m_;
  const int64_t answer_delay_ns_;
  hx::Output<hx::CurveHitsPubSubType>& hits_out_;
  hx::Timer& delay_timer_;
  hx::Output<hx::SceneInfoPubSubType>& info_out_;
  hx::DurationHistogram& query_time_;
  hx::Counter& answered_metric_;
  hx::Counter& stale_metric_;
  hx::Counter& no_tables_metric_;
  std::optional<lookup::LookupTables> tables_;
  hx::CurveHits out_;
  lookup::CurveFrames world_from_curve_;
  lookup::CurveHits hits_;
  bool held_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  return hx::run_component<AnalyticSceneNode>(
      argc, argv,
      {"analytic_scene",
       "hx_analytic_scene: TEST/DEMO STAND-IN for the scene service. Answers hx/lookup/{glove}/frames with\n"
       "hx/scene/{glove}/curve_hits cast against an analytic world (boxes, half-spaces) from YAML. Example:\n"
       "  hx_analytic_scene --scene config/scenes/analytic_book.yaml",
       0.0, hx::kControlPriority, "scene_service", hx::kServesGlove});  // stands in for the scene service, under its grants
}
