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
#include "hx/core/msg_eigen.h"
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
  hx::run_node_main("hx_demo_environment", [&]() -> int {
    const hx::demo_env::DemoEnvironmentModel model = hx::demo_env::load_demo_environment(hx::load_config(config_file));
    hx::demo_env::DemoEnvironmentData data = hx::demo_env::make_demo_environment_data(model);
    hx::NodeRuntime node(node_options);
    hx::Participant& p = node.participant();
    hx::Reader<hx::EffectorStatePubSubType> effector_in(p, "hx/cable/effector", "control_fast", nullptr,
                                                        node.input_deadline_sink());
    hx::Writer<hx::WrenchRequestPubSubType> wrench_out(p, "hx/cable/wrench_request", "control_fast", node.name());
    std::atomic<double>& grasped_metric = node.metric("grasped");
    std::atomic<double>& contact_metric = node.metric("wall_contact");
    // Where the cylinder is (it follows the hand while grasped).
    std::atomic<double>& object_x_metric = node.metric("object_x_m");
    std::atomic<double>& object_y_metric = node.metric("object_y_m");
    std::atomic<double>& object_z_metric = node.metric("object_z_m");
    hx::EffectorState in;
    hx::WrenchRequest out;
    hx::demo_env::EffectorState effector;
    node.set_state(hx::NodeState::kRunning);
    hx::FixedRateLoop loop(node.period_ns(), node.loop_statistics());
    while (loop.wait_next(node.stop_flag())) {
      if (!effector_in.take_latest(in) || in.status() != hx::KINEMATICS_OK) continue;
      effector.position_m = hx::to_eigen(in.world_from_effector().position());
      effector.orientation = hx::to_eigen(in.world_from_effector().orientation());
      effector.grasp_radius_m = in.grasp_radius_m();
      effector.velocity_mps = hx::to_eigen(in.linear_velocity());
      effector.grasp_rate_mps = in.grasp_radius_rate();
      const hx::demo_env::WrenchRequest w = hx::demo_env::compute_wrench(model, data, effector);
      out.effector_seq(in.header().seq());
      hx::to_msg(w.force_n, out.force_n());
      hx::to_msg(w.moment_nm, out.moment_nm());
      out.grasp_force_n(w.grasp_force_n);
      out.grasp_enabled(true);
      hx::CableGraspStop& stop = out.grasp_stop();
      stop.active(w.grasp_stop.active);
      stop.radius_m(w.grasp_stop.radius_m);
      stop.stiffness_n_per_m(w.grasp_stop.stiffness_n_per_m);
      stop.damping_n_s_per_m(w.grasp_stop.damping_n_s_per_m);
      stop.integral_n_per_m_s(w.grasp_stop.integral_n_per_m_s);
      stop.force_limit_n(w.grasp_stop.force_limit_n);
      wrench_out.write(out);
      grasped_metric.store(w.grasped ? 1.0 : 0.0);
      contact_metric.store(w.wall_contact ? 1.0 : 0.0);
      const Eigen::Vector3d object = data.world_from_object.translation();
      object_x_metric.store(object.x());
      object_y_metric.store(object.y());
      object_z_metric.store(object.z());
    }
    return 0;
  });
}
