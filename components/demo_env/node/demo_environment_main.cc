// hx_demo_environment — the paper's section-6 scene, behind the wrench topic.
//
// Reads                                   Writes
//   hx/cable/{platform}/effector  control_fast 1 kHz   hx/cable/{platform}/wrench_request  control_fast, one per effector (echoes its seq)
//                                           hx/diagnostics/status    1 Hz
//
// A cube frame of walls 300 mm apart (god-object proxy, spring-damper) and a
// graspable cylinder of radius 60 mm that follows the hand once grasped. The
// scene service replaces it behind the same topic.
#include <spdlog/spdlog.h>

#include "hx/core/component.h"
#include "hx/core/config_path.h"
#include "hx/core/msg_eigen.h"
#include "hx/demo_env/demo_environment.h"
#include "tension_messages.h"

namespace {

class DemoEnvironmentNode final : public hx::Component {
 public:
  struct Options {
    std::string config_file = hx::default_config_path("cable/demo_env.yaml");
  };
  using Config = hx::demo_env::DemoEnvironmentModel;
  static void add_options(hx::CommandLine& app, Options& o) {
    app.add_option("--config", o.config_file, "Scene configuration (YAML)")->capture_default_str();
  }
  static Config configure(const Options& o, hx::NodeOptions&) {
    return hx::demo_env::load_demo_environment(hx::load_config(o.config_file));
  }

  DemoEnvironmentNode(hx::NodeRuntime& node, const Config& model)
      : Component(node),
        model_(model),
        data_(hx::demo_env::make_demo_environment_data(model_)),
        wrench_out_(output(hx::topics::kWrenchRequest)),
        grasped_(node.gauge("grasped")),
        contact_(node.gauge("wall_contact")),
        object_x_(node.gauge("object_x_m")),  // where the cylinder is (it follows the hand while grasped)
        object_y_(node.gauge("object_y_m")),
        object_z_(node.gauge("object_z_m")) {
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
    effector_.grasp_rate_mps = in.grasp_radius_rate();
    effector_.stamp_ns = in.header().stamp_ns();
    const hx::demo_env::WrenchRequest w = hx::demo_env::compute_wrench(model_, data_, effector_);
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

  const hx::demo_env::DemoEnvironmentModel model_;
  hx::demo_env::DemoEnvironmentData data_;
  hx::Output<hx::WrenchRequestPubSubType>& wrench_out_;
  hx::Gauge &grasped_, &contact_, &object_x_, &object_y_, &object_z_;
  hx::demo_env::EffectorState effector_;
  hx::WrenchRequest out_;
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
