// Fuzz target: the scene service's file (config/scenes/service.yaml) as
// hx_scene_service reads it at start: hx::scene::load_service_config(path)
// (hx/scene/service_config.h), the function the node calls. Input: the
// YAML text, written to a scratch directory as scenes/service.yaml. The
// scene it names is not loaded here (that is fuzz_scene_yaml's).
//
// A bad file ends in an exception (hx::ConfigError; std::exception from
// yaml-cpp's conversions); an accepted one must give what the service
// builds its contact models from: a finite, non-empty contact region, the
// proxies' and the haptics' values within their documented ranges, the
// effector's sphere the haptic proxy's, a positive report period and a
// scene file named beside the service file (or absolute).
#include <exception>
#include <string>

#include "fuzz_support.h"
#include "hx/scene/service_config.h"

using hx::fuzz::within;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string dir = hx::fuzz::scratch_dir() + "/scenes";
  hx::fuzz::write_file(dir + "/service.yaml", data, size);
  try {
    const hx::scene::ServiceConfig c = hx::scene::load_service_config(dir + "/service.yaml");
    HX_FUZZ_CHECK(c.contact_region.min().allFinite() && c.contact_region.max().allFinite());
    HX_FUZZ_CHECK((c.contact_region.min().array() < c.contact_region.max().array()).all());
    HX_FUZZ_CHECK(within(c.fingertip_proxy.radius_m, 0.001, 0.05));
    HX_FUZZ_CHECK(within(c.haptics.proxy.radius_m, 0.001, 0.2) && c.effector_shape.radius_m == c.haptics.proxy.radius_m);
    HX_FUZZ_CHECK(within(c.haptics.stiffness_n_per_m_per_a, 0.0, 1e5) && within(c.haptics.damping_n_s_per_m, 0.0, 1e3));
    HX_FUZZ_CHECK(within(c.haptics.force_limit_n, 0.0, 200.0));
    HX_FUZZ_CHECK(within(c.box_coupling.stiffness_n_per_m, 0.0, 1e6) && within(c.box_coupling.damping_n_s_per_m, 0.0, 1e4));
    HX_FUZZ_CHECK(c.effector_contact_period_ns >= 1'000'000 && c.effector_contact_period_ns <= 1'000'000'000);
    HX_FUZZ_CHECK(c.scene_file.empty() || c.scene_file[0] == '/' || c.scene_file.rfind(dir + "/", 0) == 0);
  } catch (const std::exception&) {
  }
  return 0;
}
