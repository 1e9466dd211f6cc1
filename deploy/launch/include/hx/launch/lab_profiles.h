// The DDS profiles of one lab host, generated from the lab file (nobody
// edits XML by hand). `hx launch LAB --host NAME` writes them and points its
// nodes at them; `hx deploy profiles LAB --host NAME` prints them for tools
// and third-party Fast DDS clients on that host.
//
// The endpoint QoS profiles (control_fast, control_slow, latched,
// diagnostics) are copied from config/dds/hx_profiles.xml, so they have one
// source. The participant profiles are made for the host:
//   hx_lab           every node. UDP on the host's lab address, shared memory
//                    between the processes of the host, no multicast.
//                    simple discovery: the lab's host addresses are the
//                    unicast initial peers. server discovery: a CLIENT of
//                    every server of the lab (a server's id is its position).
//   hx_lab_observer  tools and the recorder: as hx_lab, but a SUPER_CLIENT in
//                    server mode, so that it learns every endpoint.
#pragma once

#include <string>

#include "hx/launch/deployment.h"

namespace hx::launch {

/// Each UDP socket's receive buffer (SO_RCVBUF) in the generated profiles:
/// why 4 MiB is in lab_profiles.cc. The kernel caps it at net.core.rmem_max.
constexpr int kLabUdpReceiveBufferBytes = 4 * 1024 * 1024;

/// The Fast DDS XML profiles file of `host` in `lab` (a full document),
/// built on `base_profiles_file` (config/dds/hx_profiles.xml). Throws
/// hx::ConfigError for an unknown host or an unreadable base file.
std::string lab_profiles_xml(const Deployment& lab, const std::string& host, const std::string& base_profiles_file);

/// The RTPS UDP ports a host's firewall must let in for `domain` (Fast DDS
/// defaults: PB 7400, DG 250, PG 2, d0 0, d1 10, d2 1, d3 11), for up to
/// `participants` participants on the host, as text for docs and --help.
std::string rtps_ports_text(int domain, int participants);

}  // namespace hx::launch
