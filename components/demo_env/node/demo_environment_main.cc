// hx_demo_environment — the paper's section-6 scene, behind the wrench topic.
//
// Reads                                   Writes
//   hx/cable/{platform}/effector  control_fast 1 kHz   hx/cable/{platform}/wrench_request  control_fast, one per effector (echoes its seq)
//   hx/world/objects  control_fast 1 kHz, passive (--world)  hx/cable/{platform}/object_wrench   control_fast, one per effector (--world)
//   hx/frames/static  latched, passive (--world)
//   hx/lookup/{glove}/grasp  control_slow, passive (--world --grasp-glove NAME)
//                                           hx/diagnostics/status    1 Hz
//
// A cube frame of walls 300 mm apart (god-object proxy, spring-damper) and a
// graspable cylinder of radius 60 mm that follows the hand once grasped. The
// scene service replaces it behind the same topic.
//
// --world: the hand also touches hx_world's movable boxes at their newest
// published states (read when an effector estimate comes, never waited
// for), and the reaction of each contact goes back to hx_world on
// object_wrench, echoing the effector's seq and the world step it was
// computed against (docs/scene.md, "Coupling"). The boxes are in the
// world's frame, the hand in its platform's: world_from_platform comes from
// hx/frames/static (hx_frames) when it places platform_{platform}, else the
// platform's centre is the world's origin (said once). The world lost (no
// hx/world/objects for --world-timeout-ms: hx_world killed, its host gone):
// its boxes are no longer rendered, so that the hand meets free space, not a
// box frozen where it was last seen; the walls stay. The node is degraded
// and counts it (world_losses) until the world publishes again, and the
// boxes come back at the poses the world resumes from; a box the hand is
// inside when it comes back is not rendered until the hand has left it (its
// spring would otherwise throw the hand out at the force limit).
//
// --grasp-glove NAME (with --world): the glove NAME is worn on this hand;
// while hx/lookup/NAME/grasp says it holds an object (the newest, read per
// estimate; none when it is older than --grasp-timeout-ms), that object is
// coupled to the hand (docs/scene.md, "Grasp"): the platform carries its
// weight, and it falls when the hand opens.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <optional>

#include "hx/core/component.h"
#include "hx/core/config_path.h"
#include "hx/core/frame_messages.h"
#include "hx/core/frames.h"
#include "hx/core/msg_eigen.h"
#include "hx/demo_env/demo_environment.h"
#include "tension_messages.h"

namespace {

class DemoEnvironmentNode final : public hx::Component {
 public:
  struct Options {
    std::string config_file = hx::default_config_path("cable/demo_env.yaml");
    bool world = false;
    double world_timeout_ms = 10.0;
    std::string grasp_glove;
    double grasp_timeout_ms = 50.0;
  };
  struct Config {
    hx::demo_env::DemoEnvironmentModel model;
    bool world = false;
    int64_t world_timeout_ns = 0;
    std::string grasp_glove;
    int64_t grasp_timeout_ns = 0;
  };
  static void add_options(hx::CommandLine& app, Options& o) {
    app.add_option("--config", o.config_file, "Scene configuration (YAML)")->capture_default_str();
    app.add_flag("--world", o.world,
                 "Touch hx_world's movable boxes (hx/world/objects) and send their reactions on object_wrench");
    app.add_option("--world-timeout-ms", o.world_timeout_ms,
                   "--world: after this long without hx/world/objects the boxes are lost and no longer rendered")
        ->capture_default_str()
        ->range(1.0, 1000.0);
    app.add_option("--grasp-glove", o.grasp_glove,
                   "--world: the glove worn on this hand; the object hx/lookup/NAME/grasp says it holds is coupled "
                   "to the hand (docs/scene.md, \"Grasp\")")
        ->check([](const std::string& name) { return hx::device_name_error(name); }, "NAME");
    app.add_option("--grasp-timeout-ms", o.grasp_timeout_ms,
                   "--grasp-glove: a grasp state older than this holds nothing (the lookup or the glove stopped)")
        ->capture_default_str()
        ->range(1.0, 10000.0);
  }
  static Config configure(const Options& o, hx::NodeOptions&) {
    if (!o.grasp_glove.empty() && !o.world)
      throw hx::ConfigError("--grasp-glove " + o.grasp_glove + " needs --world: the objects it holds are hx_world's");
    return {hx::demo_env::load_demo_environment(hx::load_config(o.config_file)), o.world,
            static_cast<int64_t>(o.world_timeout_ms * 1e6), o.grasp_glove,
            static_cast<int64_t>(o.grasp_timeout_ms * 1e6)};
  }

  DemoEnvironmentNode(hx::NodeRuntime& node, const Config& config)
      : Component(node),
        model_(config.model),
        data_(hx::demo_env::make_demo_environment_data(model_)),
        wrench_out_(output(hx::topics::kWrenchRequest)),
        grasped_(node.gauge("grasped")),
        contact_(node.gauge("wall_contact")),
        object_x_(node.gauge("object_x_m")),  // where the cylinder is (it follows the hand while grasped)
        object_y_(node.gauge("object_y_m")),
        object_z_(node.gauge("object_z_m")),
        world_timeout_ns_(config.world_timeout_ns),
        grasp_timeout_ns_(config.grasp_timeout_ns) {
    if (config.world) {
      hx::InputOptions passive;
      passive.passive = true;
      world_in_ = &input(hx::topics::kWorldObjects, [](const hx::WorldObjects&, const hx::Received&) {}, passive);
      frames_in_ = &input(hx::topics::kFramesStatic, [](const hx::FrameTransforms&, const hx::Received&) {}, passive);
      object_wrench_out_ = &output(hx::topics::kObjectWrench);
      object_contacts_ = &node.gauge("object_contacts");
      world_live_ = &node.gauge("world_live");
      world_losses_ = &node.counter("world_losses");
      object_wrench_.forces().reserve(hx::demo_env::kMaxObjectContacts);  // no allocation per answer
      if (!config.grasp_glove.empty()) {
        grasp_devices_.glove = config.grasp_glove;
        grasp_devices_.platform = devices().platform;
        hx::InputOptions grasp = passive;
        grasp.devices = &grasp_devices_;
        grasp_in_ = &input(hx::topics::kGloveGrasp, [](const hx::GloveGrasp&, const hx::Received&) {}, grasp);
        held_gauge_ = &node.gauge("held_object");
        held_gauge_->set(-1.0);
        spdlog::info("{}: the glove {} is worn on this hand: the object it holds is coupled to it", name(),
                     config.grasp_glove);
      }
    }
    hx::InputOptions trigger;
    trigger.counts_as_cycle = true;
    input(hx::topics::kCableEffector, [this](const hx::EffectorState& e, const hx::Received&) { on_effector(e); },
          trigger);
  }

 private:
  /// One haptic answer per effector estimate, echoing its seq.
  void on_effector(const hx::EffectorState& in) {
    if (in.status() != hx::KINEMATICS_OK) return;
    effector_.position_m = hx::to_eigen(in.platform_from_effector().position());
    effector_.orientation = hx::to_eigen(in.platform_from_effector().orientation());
    effector_.grasp_radius_m = in.grasp_radius_m();
    effector_.velocity_mps = hx::to_eigen(in.linear_velocity());
    effector_.angular_velocity_radps = hx::to_eigen(in.angular_velocity());
    effector_.grasp_rate_mps = in.grasp_radius_rate();
    effector_.stamp_ns = in.header().stamp_ns();
    const hx::demo_env::WrenchRequest w =
        world_in_ ? touch_world(in) : hx::demo_env::compute_wrench(model_, data_, effector_);
    out_.effector_seq(in.header().seq());
    hx::to_msg(w.force_n, out_.force_n());
    hx::to_msg(w.moment_nm, out_.moment_nm());
    out_.grasp_force_n(w.grasp_force_n);
    out_.grasp_enabled(true);
    hx::tension::to_message(w.grasp_stop, out_.grasp_stop());
    wrench_out_.write(out_, in.header().stamp_ns());
    grasped_.set(w.grasped ? 1.0 : 0.0);
    contact_.set(w.wall_contact ? 1.0 : 0.0);
    const Eigen::Vector3d object = data_.world_from_object.translation();
    object_x_.set(object.x());
    object_y_.set(object.y());
    object_z_.set(object.z());
  }

  /// The haptic answer with the world's boxes at their newest states; their
  /// reactions go to hx_world.
  hx::demo_env::WrenchRequest touch_world(const hx::EffectorState& in) {
    const int64_t now_ns = hx::monotonic_ns();
    if (frames_in_->take_newest(frames_)) place_platform();
    if (world_in_->take_newest(world_)) {
      const bool returned = world_lost_;
      if (world_lost_) {
        world_lost_ = false;
        node().set_state(hx::NodeState::kRunning);
        spdlog::warn("{}: hx/world/objects again (step {}): the boxes are rendered again", name(), world_.step());
      }
      if (world_seen_ns_ == 0 && !placed_)
        spdlog::info("{}: no hx/frames/static placing {} (yet): its centre is taken as the world's origin", name(),
                     hx::frames::platform(devices()));
      world_seen_ns_ = now_ns;
      world_live_->set(1.0);
      box_count_ = std::min(world_.objects().size(), boxes_.size());
      for (std::size_t i = 0; i < box_count_; ++i) {
        const hx::WorldObject& o = world_.objects()[i];
        hx::demo_env::MovableBox& b = boxes_[i];
        b.object_index = static_cast<uint32_t>(i);
        b.size_m = hx::to_eigen(o.size_m());
        b.cylinder = o.shape() == hx::WORLD_SHAPE_CYLINDER;
        // In the platform's frame, as the hand (world_from_box keeps its name: the environment's world).
        b.world_from_box = platform_from_world_ * hx::to_isometry(o.world_from_object());
        b.linear_velocity_mps = platform_from_world_.linear() * hx::to_eigen(o.linear_velocity());
        b.angular_velocity_radps = platform_from_world_.linear() * hx::to_eigen(o.angular_velocity());
        if (returned) inside_on_return_[i] = inside(b);
      }
    } else if (!world_lost_ && world_seen_ns_ > 0 && now_ns - world_seen_ns_ > world_timeout_ns_) {
      world_lost_ = true;  // not rendered: a box frozen at its last pose would hold the hand in free space
      box_count_ = 0;
      world_losses_->increment();
      world_live_->set(0.0);
      node().set_state(hx::NodeState::kDegraded);
      spdlog::warn("{}: no hx/world/objects for {} ms (last step {}): the world is lost, its boxes are not rendered",
                   name(), world_timeout_ns_ / 1'000'000, world_.step());
    }
    std::size_t rendered = 0;
    for (std::size_t i = 0; i < box_count_; ++i) {
      if (inside_on_return_[i] && !(inside_on_return_[i] = inside(boxes_[i]))) {
        spdlog::info("{}: the hand has left box {}: it is rendered again", name(), i);
      }
      if (!inside_on_return_[i]) rendered_[rendered++] = boxes_[i];
    }
    const hx::demo_env::WrenchRequest w =
        hx::demo_env::compute_wrench(model_, data_, effector_, rendered_.data(), rendered, contacts_, held_object(now_ns));
    object_wrench_.effector_seq(in.header().seq());
    object_wrench_.objects_step(world_.step());
    object_wrench_.forces().resize(contacts_.count);
    for (std::size_t c = 0; c < contacts_.count; ++c) {
      hx::ObjectForce& f = object_wrench_.forces()[c];
      f.object_index(contacts_.contacts[c].object_index);
      hx::to_msg(Eigen::Vector3d(world_from_platform_.linear() * contacts_.contacts[c].force_n), f.force_n());
      hx::to_msg(Eigen::Vector3d(world_from_platform_ * contacts_.contacts[c].point_m), f.point_m());
    }
    object_wrench_out_->write(object_wrench_, in.header().stamp_ns());
    object_contacts_->set(static_cast<double>(contacts_.count));
    return w;
  }

  /// world_from_platform from the frame tree (latched, on change: may log).
  void place_platform() {
    const std::string frame = hx::frames::platform(devices());
    std::optional<Eigen::Isometry3d> placed;
    try {
      placed = hx::from_message(frames_).find(hx::frames::kWorld, frame);
    } catch (const std::exception& e) {
      node().report_error(std::string("hx/frames/static: ") + e.what());
      return;
    }
    if (!placed) {
      spdlog::warn("{}: hx/frames/static does not place {}: its centre is taken as the world's origin", name(), frame);
      return;
    }
    world_from_platform_ = *placed;
    platform_from_world_ = placed->inverse();
    placed_ = true;
    const Eigen::Vector3d t = placed->translation();
    spdlog::info("{}: world_from_{} from hx/frames/static: [{:.4f}, {:.4f}, {:.4f}] m", name(), frame, t.x(), t.y(),
                 t.z());
  }

  /// The object the glove on this hand holds now (-1: none, no glove, or
  /// its newest grasp state older than --grasp-timeout-ms).
  int held_object(int64_t now_ns) {
    if (grasp_in_ == nullptr) return -1;
    if (grasp_in_->take_newest(grasp_)) grasp_seen_ns_ = now_ns;
    const int held = grasp_seen_ns_ > 0 && now_ns - grasp_seen_ns_ <= grasp_timeout_ns_ ? grasp_.held_object() : -1;
    if (held != last_held_) {
      spdlog::info("{}: the glove {} {} object {}", name(), grasp_devices_.glove, held >= 0 ? "holds" : "let go of",
                   held >= 0 ? held : last_held_);
      held_gauge_->set(held);
      last_held_ = held;
    }
    return held;
  }

  /// The hand's sphere touches or is inside `box`.
  bool inside(const hx::demo_env::MovableBox& box) const {
    double depth = 0.0;
    Eigen::Vector3d normal, point;
    return hx::demo_env::sphere_box_contact(effector_.position_m, effector_.grasp_radius_m, box, depth, normal, point);
  }

  const hx::demo_env::DemoEnvironmentModel model_;
  hx::demo_env::DemoEnvironmentData data_;
  hx::Output<hx::WrenchRequestPubSubType>& wrench_out_;
  hx::Gauge &grasped_, &contact_, &object_x_, &object_y_, &object_z_;
  hx::demo_env::EffectorState effector_;
  hx::WrenchRequest out_;
  // --world only.
  hx::Input<hx::WorldObjectsPubSubType>* world_in_ = nullptr;
  hx::Output<hx::ObjectWrenchPubSubType>* object_wrench_out_ = nullptr;
  hx::Gauge* object_contacts_ = nullptr;
  hx::Gauge* world_live_ = nullptr;
  hx::Counter* world_losses_ = nullptr;
  hx::Input<hx::FrameTransformsPubSubType>* frames_in_ = nullptr;
  hx::FrameTransforms frames_;
  Eigen::Isometry3d world_from_platform_ = Eigen::Isometry3d::Identity();  // until hx/frames/static places it
  Eigen::Isometry3d platform_from_world_ = Eigen::Isometry3d::Identity();
  bool placed_ = false;
  const int64_t world_timeout_ns_;
  int64_t world_seen_ns_ = 0;  // monotonic, the newest hx/world/objects taken (0: none yet)
  bool world_lost_ = false;
  hx::WorldObjects world_;
  std::array<hx::demo_env::MovableBox, 128> boxes_{};  // WorldObjects.objects' bound
  std::array<hx::demo_env::MovableBox, 128> rendered_{};  // those not held back after the world's return
  std::array<bool, 128> inside_on_return_{};             // the hand inside it when the world came back
  std::size_t box_count_ = 0;
  hx::demo_env::ObjectContacts contacts_;
  hx::ObjectWrench object_wrench_;
  // --grasp-glove only.
  hx::DeviceNames grasp_devices_;
  hx::Input<hx::GloveGraspPubSubType>* grasp_in_ = nullptr;
  hx::GloveGrasp grasp_;
  int64_t grasp_seen_ns_ = 0;  // monotonic, the newest grasp state taken (0: none yet)
  int last_held_ = -1;
  const int64_t grasp_timeout_ns_;
  hx::Gauge* held_gauge_ = nullptr;
};

}  // namespace

int main(int argc, char** argv) {
  return hx::run_component<DemoEnvironmentNode>(
      argc, argv,
      {"demo_environment",
       "hx_demo_environment: walls 300 mm apart and a 60 mm cylinder (seed 001, sec. 6) for the platform.\n"
       "Answers every hx/cable/{platform}/effector with an hx/cable/{platform}/wrench_request echoing its seq.",
       0.0, hx::kControlPriority, "", hx::kServesPlatform});
}
