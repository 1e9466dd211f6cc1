// Fuzz target: hx/cable/wrench_request from the wire to the tensions, as the
// tension solver node runs it. Input: byte 0 picks one of four fixed poses
// of the effector (modulo 4: the centre, off centre, turned, and near the
// frame where the grasp stop has no tension pattern), the rest is the
// serialized sample as Fast DDS hands it to the type on reception:
// hx::WrenchRequestPubSubType::deserialize on a SerializedPayload_t, then
// from_message (components/tension/node/tension_messages.h),
// hx::tension::check_wrench_request (the validation unit), then the
// solver's cycle at that pose (components/tension/node/tension_solver_main.cc:
// grasp stop terms, the 7x8 or 6x8 distribute_tension, the command it
// sends); the project's platform (config/cable/platform.yaml).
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
#include "hx/cablePubSubTypes.h"
#include "hx/tension/grasp_stop.h"
#include "hx/tension/structure_matrix.h"
#include "hx/tension/tension_distribution.h"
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
  ht::WrenchRequestLimits request_limits;
  ht::TensionDistributionModel model;
  gw::CableCommandLimits command_limits;
  ht::EffectorPose poses[4];
};

const Setup& setup() {
  static const Setup s = [] {
    Setup out;
    out.geometry = ht::load_geometry_file(hx::fuzz::source_dir() + "/config/cable/platform.yaml");
    out.request_limits = ht::wrench_request_limits(out.geometry);
    out.model = ht::make_tension_distribution_model(out.geometry);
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
  if (ht::check_wrench_request(received, s.request_limits, request).accepted) {
    const ht::WrenchRequestLimits& l = s.request_limits;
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

  // The solver's cycle (tension_solver_main.cc) at this pose, at rest.
  const ht::GraspStopParams& stop = request.grasp_stop;
  const ht::StructureMatrix7 k7 = ht::structure_matrix_with_grasp(s.geometry, pose);
  ht::Wrench7 wanted = request.wrench;
  bool wanted_grasp = request.grasp_enabled;
  ht::GraspStopTerms stop_terms;
  ht::GraspStopData stop_data;
  if (stop.active) {
    stop_terms = ht::grasp_stop_terms(k7, stop_data);
    if (!stop_terms.valid) {
      constexpr double kRemoteStopStiffnessMax = 2000.0;
      const double penetration = stop.radius_m - pose.grasp_radius_m;
      const double g = std::min(stop.stiffness_n_per_m, kRemoteStopStiffnessMax) * penetration;
      wanted[6] = penetration > 0.0 ? std::clamp(g, 0.0, stop.force_limit_n) : 0.0;
      wanted_grasp = true;
    }
  }
  ht::TensionDistributionData td_data;
  ht::TensionResult result;
  const bool use_grasp_row = wanted_grasp && wanted[6] > 0.0;
  if (use_grasp_row) result = ht::distribute_tension(s.model, td_data, k7, wanted);
  if (!use_grasp_row || result.status == ht::TensionStatus::kNoTautSolution) {
    const ht::StructureMatrix6 k6 = k7.topRows<6>();
    result = ht::distribute_tension(s.model, td_data, k6, wanted.head<6>());
  }
  HX_FUZZ_CHECK(result.status != ht::TensionStatus::kNonFiniteInput);
  HX_FUZZ_CHECK(within(result.wrench_scale, 0.0, 1.0));
  for (int i = 0; i < ht::kStringCount; ++i) {
    if (!within(result.tension_n[i], s.geometry.tension_min_n - kTensionSlackN, s.geometry.tension_max_n + kTensionSlackN)) {
      std::fprintf(stderr, "status %s, scale %.17g, %s row, wanted", ht::to_string(result.status), result.wrench_scale,
                   use_grasp_row ? "7x8" : "6x8");
      for (int k = 0; k < 7; ++k) std::fprintf(stderr, " %.17g", wanted[k]);
      std::fprintf(stderr, "\ntensions");
      for (int k = 0; k < ht::kStringCount; ++k) std::fprintf(stderr, " %.17g", result.tension_n[k]);
      std::fprintf(stderr, "\n");
    }
    HX_FUZZ_CHECK(within(result.tension_n[i], s.geometry.tension_min_n - kTensionSlackN, s.geometry.tension_max_n + kTensionSlackN));
  }

  // The command it sends, through the gateway's validation unit.
  gw::CableSetpoint command;
  const ht::StringArray lengths = ht::string_lengths(s.geometry, pose);
  for (int i = 0; i < ht::kStringCount; ++i) {
    command.tensions_n[i] = result.tension_n[i];
    command.lengths_m[i] = lengths[i];
    command.grasp_stop.radius_per_length[i] = stop_terms.radius_per_length[i];
    command.grasp_stop.tension_per_grasp_n[i] = stop_terms.tension_per_grasp_n[i];
  }
  command.mode = gw::ControlMode::hybrid;
  static_cast<ht::GraspStopParams&>(command.grasp_stop) = stop;
  command.grasp_stop.active = stop.active && stop_terms.valid;
  command.grasp_stop.reference_radius_m = pose.grasp_radius_m;
  gw::CableSetpoint checked;
  const hx::CheckResult verdict = gw::check_cable_command(command, s.command_limits, checked);
  if (!verdict.accepted) std::fprintf(stderr, "rejected field: %s\n", verdict.rejected_field);
  HX_FUZZ_CHECK(verdict.accepted);
  return 0;
}
