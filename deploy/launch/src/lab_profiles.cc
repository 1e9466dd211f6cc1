#include "hx/launch/lab_profiles.h"

#include <tinyxml2.h>

#include <cstdio>

#include "hx/core/config.h"

namespace hx::launch {

namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

XMLElement* add(XMLElement* parent, const char* name, const std::string& text = "") {
  XMLElement* e = parent->GetDocument()->NewElement(name);
  if (!text.empty()) e->SetText(text.c_str());
  parent->InsertEndChild(e);
  return e;
}

void add_udp_locator(XMLElement* list, const std::string& address, int port = 0) {
  XMLElement* udp = add(add(list, "locator"), "udpv4");
  add(udp, "address", address);
  if (port > 0) add(udp, "port", std::to_string(port));
}

// 44.53.<id>.5f.45.50.52.4f.53.49.4d.41: the GUID prefix fast-discovery-server
// gives server `id` (its position in the lab's list).
std::string server_prefix(std::size_t id) {
  char prefix[64];
  std::snprintf(prefix, sizeof(prefix), "44.53.%02zx.5f.45.50.52.4f.53.49.4d.41", id);
  return prefix;
}

void add_participant(XMLElement* profiles, const char* name, bool is_default, const Deployment& lab,
                     const LabHost& self, const char* server_role) {
  XMLElement* participant = profiles->GetDocument()->NewElement("participant");
  participant->SetAttribute("profile_name", name);
  if (is_default) participant->SetAttribute("is_default_profile", "true");
  profiles->InsertEndChild(participant);
  XMLElement* rtps = add(participant, "rtps");
  XMLElement* transports = add(rtps, "userTransports");
  add(transports, "transport_id", "hx_shm");
  add(transports, "transport_id", "hx_lab_udp");
  add(rtps, "useBuiltinTransports", "false");
  XMLElement* builtin = add(rtps, "builtin");
  XMLElement* discovery = add(builtin, "discovery_config");
  if (lab.discovery.mode == DiscoveryMode::server) {
    add(discovery, "discoveryProtocol", server_role);
    XMLElement* servers = add(discovery, "discoveryServersList");
    for (std::size_t id = 0; id < lab.discovery.servers.size(); ++id) {
      XMLElement* server = add(servers, "RemoteServer");
      server->SetAttribute("prefix", server_prefix(id).c_str());
      add_udp_locator(add(server, "metatrafficUnicastLocatorList"), lab.host(lab.discovery.servers[id]).address,
                      lab.discovery.port);
    }
    // How often a client pings a server it has not yet met (e.g. after a
    // partition or a server restart).
    XMLElement* ping = add(discovery, "clientAnnouncementPeriod");
    add(ping, "sec", "0");
    add(ping, "nanosec", "250000000");
  } else {
    // Tools join for a few seconds: announce often at first so that they
    // are discovered in well under a second.
    XMLElement* announcements = add(discovery, "initialAnnouncements");
    add(announcements, "count", "20");
    XMLElement* period = add(announcements, "period");
    add(period, "sec", "0");
    add(period, "nanosec", "100000000");
  }
  // A peer is lost 10 s after it last announced itself (the lease); while a
  // link is cut, its endpoints stay matched but silent, and the deadlines
  // and command timeouts of the loops take over.
  add(add(discovery, "leaseDuration"), "sec", "10");
  add(add(discovery, "leaseAnnouncement"), "sec", "1");
  add_udp_locator(add(builtin, "metatrafficUnicastLocatorList"), self.address);
  if (lab.discovery.mode == DiscoveryMode::simple) {
    XMLElement* peers = add(builtin, "initialPeersList");
    for (const LabHost& h : lab.hosts) add_udp_locator(peers, h.address);
  }
}

// The discovery server of this host (fast-discovery-server -x
// hx_lab_server@FILE): on the same transports as the host's participants.
// Fast DDS rewrites a peer locator on one of its own addresses to
// 127.0.0.1 unless its whitelist excludes loopback, so a server with the
// default transports would answer the clients of its own host on 127.0.0.1,
// where they do not listen.
void add_server(XMLElement* profiles, std::size_t id, const Deployment& lab, const LabHost& self) {
  XMLElement* participant = profiles->GetDocument()->NewElement("participant");
  participant->SetAttribute("profile_name", "hx_lab_server");
  profiles->InsertEndChild(participant);
  XMLElement* rtps = add(participant, "rtps");
  add(rtps, "prefix", server_prefix(id));
  add(add(rtps, "userTransports"), "transport_id", "hx_lab_udp");
  add(rtps, "useBuiltinTransports", "false");
  XMLElement* builtin = add(rtps, "builtin");
  XMLElement* discovery = add(builtin, "discovery_config");
  add(discovery, "discoveryProtocol", "SERVER");
  add(add(discovery, "leaseDuration"), "sec", "10");
  add(add(discovery, "leaseAnnouncement"), "sec", "1");
  add_udp_locator(add(builtin, "metatrafficUnicastLocatorList"), self.address, lab.discovery.port);
}

}  // namespace

std::string lab_profiles_xml(const Deployment& lab, const std::string& host, const std::string& base_profiles_file) {
  const LabHost& self = lab.host(host);
  XMLDocument doc;
  if (doc.LoadFile(base_profiles_file.c_str()) != tinyxml2::XML_SUCCESS)
    throw ConfigError("DDS profiles file '" + base_profiles_file + "': " +
                      (doc.ErrorStr() ? doc.ErrorStr() : "cannot be read"));
  XMLElement* profiles = doc.FirstChildElement("profiles");
  if (!profiles) throw ConfigError("DDS profiles file '" + base_profiles_file + "' has no <profiles> element");
  // Keep the endpoint QoS; replace the transports and participants.
  for (XMLElement* e = profiles->FirstChildElement(); e;) {
    XMLElement* next = e->NextSiblingElement();
    const std::string tag = e->Name();
    if (tag == "participant" || tag == "transport_descriptors") profiles->DeleteChild(e);
    e = next;
  }
  for (tinyxml2::XMLNode* n = doc.FirstChild(); n;) {  // the base file's comment is about the base file
    tinyxml2::XMLNode* next = n->NextSibling();
    if (n->ToComment() || n->ToDeclaration()) doc.DeleteChild(n);
    n = next;
  }
  std::string comment = "\n  Generated by hx from the lab file " + lab.file + " for host '" + self.name + "' (" +
                        self.address + "); discovery: " + to_string(lab.discovery.mode) +
                        ".\n  Do not edit: change the lab file and run `hx deploy profiles " + lab.file +
                        " --host " + self.name + "` (hx launch writes it itself).\n" +
                        "  Participant profiles: hx_lab (nodes), hx_lab_observer (tools, recorder)" +
                        (lab.discovery.mode == DiscoveryMode::server ? ", hx_lab_server (this host's discovery server, if any)" : "") +
                        ". Endpoint QoS\n" +
                        "  profiles as in " + base_profiles_file + ".\n";
  doc.InsertFirstChild(doc.NewComment(comment.c_str()));
  doc.InsertFirstChild(doc.NewDeclaration());

  XMLElement* descriptors = doc.NewElement("transport_descriptors");
  profiles->InsertFirstChild(descriptors);
  XMLElement* udp = add(descriptors, "transport_descriptor");
  add(udp, "transport_id", "hx_lab_udp");
  add(udp, "type", "UDPv4");
  add(add(udp, "interfaceWhiteList"), "address", self.address);
  add(udp, "maxInitialPeersRange", "32");
  // A socket's receive buffer holds the datagrams that arrive while its
  // reader thread waits for a core. At the kernel's default (rmem_default,
  // 208 KiB: ~170 of the 1 kHz loops' 300-byte datagrams, which count at
  // their ~1.2 KiB buffer size) a workstation recording two platforms lost
  // 40-70 % of them on a loaded 2-core host (RcvbufErrors; two_people_test);
  // 4 MiB holds ~300 ms of that. The kernel caps it at net.core.rmem_max
  // (docs/deployment.md, "Firewall").
  add(udp, "receiveBufferSize", std::to_string(kLabUdpReceiveBufferBytes));
  XMLElement* shm = add(descriptors, "transport_descriptor");
  add(shm, "transport_id", "hx_shm");
  add(shm, "type", "SHM");
  add(shm, "segment_size", "4194304");
  add(shm, "maxInitialPeersRange", "32");

  // After the transports, before the endpoint profiles.
  XMLDocument parts;
  XMLElement* holder = parts.NewElement("profiles");
  parts.InsertEndChild(holder);
  add_participant(holder, "hx_lab", true, lab, self, "CLIENT");
  add_participant(holder, "hx_lab_observer", false, lab, self, "SUPER_CLIENT");
  for (std::size_t id = 0; id < lab.discovery.servers.size(); ++id)
    if (lab.discovery.servers[id] == self.name) add_server(holder, id, lab, self);
  XMLElement* after = descriptors;
  for (XMLElement* p = holder->FirstChildElement(); p; p = p->NextSiblingElement()) {
    tinyxml2::XMLNode* copy = p->DeepClone(&doc);
    profiles->InsertAfterChild(after, copy);
    after = copy->ToElement();
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

std::string rtps_ports_text(int domain, int participants) {
  const int base = 7400 + 250 * domain;
  char text[256];
  std::snprintf(text, sizeof(text),
                "UDP %d-%d (discovery and data, unicast: 7400 + 250*domain + 10/11 + 2*participant, "
                "participants 0-%d on the host)",
                base + 10, base + 11 + 2 * (participants - 1), participants - 1);
  return text;
}

}  // namespace hx::launch
