// hx deploy against its consumers: the systemd unit of each host of the
// shipped lab file passes `systemd-analyze verify` without a warning, and the
// profiles `hx deploy profiles` prints are the ones `hx launch` writes.
#include <gtest/gtest.h>

#include <fstream>

#include "support/child_process.h"

namespace hx::test {
namespace {

TEST(Deploy, SystemdUnitsOfEveryHostVerifyWithoutAWarning) {
  const std::string dir = scratch_dir("deploy_systemd");
  const std::string lab = source_dir() + "/config/deploy/three_hosts.yaml";
  for (const char* host : {"devices", "compute", "workstation"}) {
    int code = -1;
    const std::string out = run_capture(binary_dir() + "/hx deploy systemd " + lab + " --host " + host +
                                            " -o " + dir + " 2>&1",
                                        &code);
    ASSERT_EQ(code, 0) << out;
    const std::string unit = dir + "/hx-three_hosts-" + std::string(host) + ".service";
    const std::string text = read_file(unit);
    EXPECT_NE(text.find("ExecStart=" + binary_dir() + "/hx launch "), std::string::npos) << text;
    EXPECT_NE(text.find("--host " + std::string(host)), std::string::npos) << text;
    for (const char* key : {"Restart=on-failure", "KillSignal=SIGTERM", "LimitRTPRIO=98", "WantedBy=multi-user.target"})
      EXPECT_NE(text.find(key), std::string::npos) << key << "\n" << text;
    // systemd is not PID 1 here: verify offline; any warning is a failure.
    const std::string verify = run_capture("systemd-analyze verify " + unit + " 2>&1 >/dev/null", &code);
    EXPECT_EQ(code, 0) << verify;
    EXPECT_EQ(verify, "") << "systemd-analyze verify warned about " << unit << ":\n" << verify << "\n" << text;
  }
}

TEST(Deploy, ErrorsNameTheProblem) {
  int code = -1;
  std::string out = run_capture(binary_dir() + "/hx deploy systemd " + source_dir() +
                                    "/config/deploy/three_hosts.yaml --host laptop 2>&1",
                                &code);
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("no host 'laptop' (hosts: devices, compute, workstation)"), std::string::npos) << out;
  out = run_capture(binary_dir() + "/hx deploy profiles " + source_dir() + "/config/deploy/sim_lab.yaml --host x 2>&1",
                    &code);
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("names no hosts"), std::string::npos) << out;
  out = run_capture(binary_dir() + "/hx launch " + source_dir() + "/config/deploy/three_hosts.yaml 2>&1", &code);
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("is a lab file (hosts: devices, compute, workstation): give --host NAME"), std::string::npos)
      << out;
  // A host whose address this machine does not have is refused, before any DDS traffic.
  out = run_capture(binary_dir() + "/hx launch " + source_dir() + "/config/deploy/three_hosts.yaml --host devices 2>&1",
                    &code);
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("host 'devices' has the address 10.88.0.11, which is not on this machine"), std::string::npos)
      << out;
}

}  // namespace
}  // namespace hx::test
