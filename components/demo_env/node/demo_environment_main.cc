// hx_demo_environment — the paper's section-6 scene, behind the wrench topic.
//
// Reads                                   Writes
//   hx/cable/effector  control_fast 1 kHz   hx/cable/wrench_request  control_fast 1 kHz
//                                           hx/diagnostics/status    1 Hz
//
// A cube frame of walls 300 mm apart (god-object proxy, spring-damper) and a
// graspable cylinder of radius 60 mm that follows the hand once grasped. The
// scene service replaces it behind the same topic.
#include <spdlog/spdlog.h>

#include <cstdio>

#include "hx/cablePubSubTypes.h"
#include "hx/core/config.h"
#include "hx/core/loop.h"
#include "hx/core/node.h"
#include "hx/core/stop.h"
#include "hx/core/topic_io.h"
#include "hx/demo_env/demo_environment.h"

#ifndef HX_CONFIG_DIR
#define HX_CONFIG_DIR "config"
#endif

int main(int argc, char** argv) {
  CLI::App app{"hx_demo_environment: walls 300 mm apart and a 60 mm cylinder (seed 001, sec. 6) for the platform"};
  hx::NodeOptions node_options;
  node_options.name = "demo_environment";
  node_options.rate_hz = 1000.0;
  hx::add_node_options(app, node_options);
  std::string config_file = std::string(HX_CONFIG_DIR) + "/cable/demo_env.yaml";
  app.add_option("--config", config_file, "Scene configuration (YAML)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  int code = 0;
  try {
    const hx::demo_env::DemoEnvironmentModel model = hx::demo_env::load_demo_environment(hx::load_config(config_file));
    hx::demo_env::DemoEnvironmentData data = hx::demo_env::make_demo_environment_data(model);
    hx::NodeRuntime node(node_options);
    hx::Participant& p = node.participant();
    hx::Reader<hx::EffectorStatePubSubType> effector_in(p, "hx/cable/effector", "control_fast", nullptr,
                                                        node.input_deadline_sink());
    hx::Writer<hx::WrenchRequestPubSubType> wrench_out(p, "hx/cable/wrench_request", "control_fast", node.name());
    std::atomic<double>& grasped_metric = node.metric("grasped");
    std::atomic<double>& contact_metric = node.metric("wall_contact");
    hx::EffectorState in;
    hx::WrenchRequest out;
    hx::demo_env::EffectorState effector;
    node.set_state(hx::NodeState::kRunning);
    hx::FixedRateLoop loop(node.period_ns(), node.loop_statistics());
    while (loop.wait_next(node.stop_flag())) {
      if (!effector_in.take_latest(in) || in.status() != hx::KINEMATICS_OK) continue;
      const hx::Pose& pose = in.world_from_effector();
      effector.position_m = Eigen::Vector3d(pose.position().x(), pose.position().y(), pose.position().z());
      effector.orientation = Eigen::Quaterniond(pose.orientation().w(), pose.orientation().x(), pose.orientation().y(),
                                                pose.orientation().z());
      effector.grasp_radius_m = in.grasp_radius_m();
      effector.velocity_mps = Eigen::Vector3d(in.linear_velocity().x(), in.linear_velocity().y(), in.linear_velocity().z());
      effector.grasp_rate_mps = in.grasp_radius_rate();
      const hx::demo_env::WrenchRequest w = hx::demo_env::compute_wrench(model, data, effector);
      out.effector_seq(in.header().seq());
      out.force_n().x(w.force_n.x());
      out.force_n().y(w.force_n.y());
      out.force_n().z(w.force_n.z());
      out.moment_nm().x(w.moment_nm.x());
      out.moment_nm().y(w.moment_nm.y());
      out.moment_nm().z(w.moment_nm.z());
      out.grasp_force_n(w.grasp_force_n);
      out.grasp_enabled(true);
      wrench_out.write(out);
      grasped_metric.store(w.grasped ? 1.0 : 0.0);
      contact_metric.store(w.wall_contact ? 1.0 : 0.0);
    }
  } catch (const hx::ConfigError& e) {
    std::fprintf(stderr, "hx_demo_environment: %s\n", e.what());
    code = 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hx_demo_environment: %s\n", e.what());
    code = 1;
  }
  hx::exit_process(code);
}
