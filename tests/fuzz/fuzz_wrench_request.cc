// Fuzz target: hx/cable/a/wrench_request from the wire to the tensions, as the
// tension solver node runs it. Input: byte 0 picks one of four fixed poses
// of the effector (modulo 4: the centre, off centre, turned, and near the
// frame where the grasp stop has no tension pattern), the rest is the
// serialized sample as Fast DDS hands it to the type on reception:
// hx::WrenchRequestPubSubType::deserialize on a SerializedPayload_t, then
// from_message (components/tension/node/tension_messages.h),
// hx::tension::check_wrench_request (the validation unit), then the
// solver's answer at that pose (hx::tension::solve_tensions, as
// components/tension/node/tension_solver_main.cc calls it: grasp stop terms,
// the 7x8 or 6x8 distribute_tension) and the command the node sends
// (to_message), taken as the cable gateway takes it (from_message); the
// project's platform (config/cable/platform.yaml).
//
// Invariants: an accepted request is finite and within its limits; the
// tensions are finite in [Tmin, Tmax] (within 1 uN) with a wrench scale in [0, 1]; the
// command the solver builds from them passes the cable gateway's own
// validation (check_cable_command) without a rejection.
#include <cstdio>
#include <cstring>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "fuzz_support.h"
#include "hx/core/safe_type.h"
#include "hx/cable_gateway/command_validation.h"
#include "cable_messages.h"
#include "hx/cablePubSubTypes.h"
#include "hx/tension/platform_solver.h"
#include "hx/tension/wrench_request.h"
#include "tension_messages.h"

namespace ht = hx::tension;
namespace gw = hx::cable_gateway;
using hx::fuzz::within;

namespace {

// Tensions may leave [Tmin, Tmax] by this much (tension_distribution_test's
// bound). The scaled-wrench path's fallback vertex was once found 8.9e-9 N
// above Tmax (docs/reliability.md, "Findings";
// regressions/wrench_request/scaled-wrench-above-tmax-*); it is clamped now.
constexpr double kTensionSlackN = 1e-9;

struct Setup {
  ht::Geometry geometry;
  ht::PlatformSolverModel solver;  // the solver's defaults (no --continuity)
  gw::CableCommandLimits command_limits;
  ht::EffectorPose poses[4];
};

const Setup& setup() {
  static const Setup s = [] {
    Setup out;
    out.geometry = ht::load_geometry_file(hx::fuzz::source_dir() + "/config/cable/platform.yaml");
    out.solver = ht::make_platform_solver_model(out.geometry);
    out.command_limits = gw::cable_command_limits(out.geometry);
    out.poses[0].grasp_radius_m = 0.06;
    out.poses[1].position_m = Eigen::Vector3d(0.1, -0.05, 0.08);
    out.poses[1].grasp_radius_m = 0.085;
    out.poses[2].position_m = Eigen::Vector3d(-0.05, 0.1, 0.0);
    out.poses[2].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()));
    out.poses[2].grasp_radius_m = 0.05;
    out.poses[3].position_m = Eigen::Vector3d(0.35, 0.35, -0.3);
    out.poses[3].grasp_radius_m = 0.04;
    return out;
  }();
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  setup();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const Setup& s = setup();
  const ht::EffectorPose& pose = s.poses[data[0] % 4];
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size - 1));
  if (size > 1) std::memcpy(payload.data, data + 1, size - 1);
  payload.length = static_cast<std::uint32_t>(size - 1);
  hx::SafeType<hx::WrenchRequestPubSubType> type;  // as hx::Reader registers it (topic_io.h)
  hx::WrenchRequest message;
  if (!type.deserialize(&payload, &message)) return 0;  // Fast DDS drops the sample

  ht::WrenchRequest received;
  ht::from_message(message, received);
  ht::WrenchRequest request;  // zero: free space, as before any request
  if (ht::check_wrench_request(received, s.solver.request_limits, request).accepted) {
    const ht::WrenchRequestLimits& l = s.solver.request_limits;
    for (int i = 0; i < 3; ++i) HX_FUZZ_CHECK(within(request.wrench[i], -l.force_max_n, l.force_max_n));
    for (int i = 3; i < 6; ++i) HX_FUZZ_CHECK(within(request.wrench[i], -l.moment_max_nm, l.moment_max_nm));
    HX_FUZZ_CHECK(within(request.wrench[6], 0.0, l.grasp_force_max_n));
    const ht::GraspStopParams& g = request.grasp_stop;
    if (g.active) HX_FUZZ_CHECK(within(g.radius_m, l.grasp_stop.radius_min_m, l.grasp_stop.radius_max_m));
    HX_FUZZ_CHECK(within(g.stiffness_n_per_m, 0.0, l.grasp_stop.stiffness_max_n_per_m));
    HX_FUZZ_CHECK(within(g.damping_n_s_per_m, 0.0, l.grasp_stop.damping_max_n_s_per_m));
    HX_FUZZ_CHECK(within(g.integral_n_per_m_s, 0.0, l.grasp_stop.integral_max_n_per_m_s));
    HX_FUZZ_CHECK(within(g.force_limit_n, 0.0, l.grasp_stop.force_limit_max_n));
  } else {
    HX_FUZZ_CHECK(request.wrench.isZero(0.0) && !request.grasp_stop.active);  // untouched
  }

  // The solver's answer at this pose, at rest (ht::solve_tensions, as
  // tension_solver_main.cc calls it once the pose is estimated).
  ht::PlatformSolverData solver;
  solver.estimate.valid = true;
  solver.estimate.pose = pose;
  const ht::TensionAnswer answer = ht::solve_tensions(s.solver, solver, request);
  const ht::TensionResult& result = answer.distribution;
  HX_FUZZ_CHECK(result.status != ht::TensionStatus::kNonFiniteInput);
  HX_FUZZ_CHECK(within(result.wrench_scale, 0.0, 1.0));
  for (int i = 0; i < ht::kStringCount; ++i) {
    if (!within(result.tension_n[i], s.geometry.tension_min_n - kTensionSlackN, s.geometry.tension_max_n + kTensionSlackN)) {
      std::fprintf(stderr, "status %s, scale %.17g, grasp stop %s, request", ht::to_string(result.status),
                   result.wrench_scale, answer.grasp_stop_remote ? "rendered by the solver" : "in the gateway");
      for (int k = 0; k < 7; ++k) std::fprintf(stderr, " %.17g", request.wrench[k]);
      std::fprintf(stderr, "\ntensions");
      for (int k = 0; k < ht::kStringCount; ++k) std::fprintf(stderr, " %.17g", result.tension_n[k]);
      std::fprintf(stderr, "\n");
    }
    HX_FUZZ_CHECK(within(result.tension_n[i], s.geometry.tension_min_n - kTensionSlackN, s.geometry.tension_max_n + kTensionSlackN));
  }

  // The command it sends (the node's to_message), as the gateway takes it
  // (from_message), through the gateway's validation unit.
  hx::CableCommand sent;
  ht::to_message(answer, sent);
  gw::CableSetpoint command;
  gw::from_message(sent, command);
  gw::CableSetpoint checked;
  const hx::CheckResult verdict = gw::check_cable_command(command, s.command_limits, checked);
  if (!verdict.accepted) std::fprintf(stderr, "rejected field: %s\n", verdict.rejected_field);
  HX_FUZZ_CHECK(verdict.accepted);
  return 0;
}
