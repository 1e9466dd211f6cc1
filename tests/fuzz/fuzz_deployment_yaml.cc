// Fuzz target: the deployment file loader behind `hx launch`
// (config/deploy/*.yaml), hx::launch::load_deployment(file, binary_dir).
// Input: the YAML text, written to a scratch directory as
// deploy/deployment.yaml; the binary directory next to it holds empty
// executables named as the project's nodes, so that commands resolve as
// they would next to hx (the loader checks they are executable there).
//
// A bad file ends in an exception (hx::ConfigError, std::exception from
// yaml-cpp's conversions); an accepted one must be launchable: a non-empty
// list of nodes with unique names, commands that resolve, delays within
// [0, 60] s, an existing working directory. A lab file (with hosts) must
// put every node on one of its hosts, and give each host DDS profiles
// (hx::launch::lab_profiles_xml) that name its address and no loopback.
// Devices: every device node serves a declared device, and a glove is
// mounted on a declared platform only.
#include <sys/stat.h>
#include <unistd.h>

#include <exception>
#include <set>
#include <string>

#include "fuzz_support.h"
#include "hx/launch/deployment.h"
#include "hx/launch/lab_profiles.h"

namespace {

std::string binary_dir() { return hx::fuzz::scratch_dir() + "/bin"; }

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  for (const char* node : {"hx_probe", "hx_recorder", "hx_cable_gateway", "hx_tension_solver", "hx_demo_environment",
                           "hx_scene_service", "hx_lookup_service", "hx_dexmo_gateway", "hx_analytic_scene",
                           "hx_frames"}) {
    const std::string path = binary_dir() + "/" + node;
    hx::fuzz::write_file(path, std::string("#!/bin/sh\nexit 0\n"));
    ::chmod(path.c_str(), 0755);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string file = hx::fuzz::scratch_dir() + "/deploy/deployment.yaml";
  hx::fuzz::write_file(file, data, size);
  try {
    const hx::launch::Deployment d = hx::launch::load_deployment(file, binary_dir());
    HX_FUZZ_CHECK(!d.nodes.empty());
    HX_FUZZ_CHECK(!d.working_directory.empty() && ::access(d.working_directory.c_str(), X_OK) == 0);
    std::set<std::string> names;
    for (const hx::launch::NodeSpec& n : d.nodes) {
      HX_FUZZ_CHECK(names.insert(n.name).second);
      HX_FUZZ_CHECK(hx::fuzz::within(n.start_delay_s, 0.0, 60.0));
      const std::string resolved = hx::launch::resolve_command(n.command, binary_dir());
      HX_FUZZ_CHECK(resolved.find('/') == std::string::npos || ::access(resolved.c_str(), X_OK) == 0);
    }
    for (const hx::launch::NodeSpec& n : d.nodes) {
      if (n.device.empty()) continue;
      bool declared = false;
      for (const hx::launch::DeviceSpec& device : d.devices) declared = declared || device.name == n.device;
      HX_FUZZ_CHECK(declared);
    }
    for (const hx::launch::DeviceSpec& glove : d.devices) {
      if (glove.mounted_on.empty()) continue;
      HX_FUZZ_CHECK(glove.kind == hx::launch::DeviceKind::glove);
      bool on_platform = false;
      for (const hx::launch::DeviceSpec& p : d.devices)
        on_platform = on_platform || (p.name == glove.mounted_on && p.kind == hx::launch::DeviceKind::platform);
      HX_FUZZ_CHECK(on_platform);
    }
    if (d.is_lab()) {
      std::size_t placed = 0;
      for (const hx::launch::LabHost& h : d.hosts) {
        placed += d.nodes_on(h.name).size();
        const std::string xml =
            hx::launch::lab_profiles_xml(d, h.name, hx::fuzz::source_dir() + "/config/dds/hx_profiles.xml");
        HX_FUZZ_CHECK(xml.find("<address>" + h.address + "</address>") != std::string::npos);
        HX_FUZZ_CHECK(xml.find("127.0.0.1") == std::string::npos);
      }
      HX_FUZZ_CHECK(placed == d.nodes.size());
    }
  } catch (const std::exception&) {
  }
  return 0;
}
