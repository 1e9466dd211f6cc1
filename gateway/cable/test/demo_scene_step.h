// In-process stand-in for the DDS graph's environment + solver, shared by the
// closed-loop gateway tests: the sim hand's pose of the previous cycle
// (instead of forward kinematics) -> the demo scene's wrench request ->
// optimal tensions for it -> the cable command.
#pragma once

#include "hx/cable_gateway/sim_driver.h"
#include "hx/demo_env/demo_environment.h"
#include "hx/tension/tension_distribution.h"

namespace hx::cable_gateway::testing {

struct DemoSceneStep {
  demo_env::WrenchRequest request;
  tension::TensionResult solved;
  CableSetpoint command;
};

inline DemoSceneStep demo_scene_step(const demo_env::DemoEnvironmentModel& scene, demo_env::DemoEnvironmentData& scene_data,
                                     const tension::TensionDistributionModel& solver,
                                     tension::TensionDistributionData& solver_data, const tension::Geometry& geometry,
                                     const SimDiagnostics& d) {
  DemoSceneStep step;
  demo_env::EffectorState effector;
  effector.position_m = d.hand_pose.position_m;
  effector.orientation = d.hand_pose.orientation;
  effector.grasp_radius_m = d.hand_pose.grasp_radius_m;
  effector.velocity_mps = d.hand_velocity_mps;
  step.request = demo_env::compute_wrench(scene, scene_data, effector);
  tension::Wrench6 wrench;
  wrench << step.request.force_n, step.request.moment_nm;
  step.solved = tension::distribute_tension(solver, solver_data, tension::structure_matrix(geometry, d.hand_pose), wrench);
  for (int s = 0; s < kStringCount; ++s) step.command.tensions_n[s] = step.solved.tension_n[s];
  return step;
}

}  // namespace hx::cable_gateway::testing
