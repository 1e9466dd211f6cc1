// hx_peer_client — a third-party Fast DDS subscriber that knows nothing of
// hx but the lab file's addresses: no hx library, no XML profile, Fast DDS's
// own UDPv4 transport. It subscribes to hx/cable/a/state (idl/hx) for a while
// and prints how many samples it got from which writer host.
//
//   hx_peer_client --peers 10.88.0.11,10.88.0.12,10.88.0.13 [--seconds 5]
//   hx_peer_client --servers 10.88.0.12:11811,10.88.0.13:11811   (discovery-server mode)
//
// Used by tests/multihost_test.cc. Exit 0 when samples arrived, 1 otherwise.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hx/cablePubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

rtps::Locator_t udp(const std::string& address, uint32_t port) {
  rtps::Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(l, address);
  l.port = port;
  return l;
}

int usage() {
  std::fprintf(stderr,
               "usage: hx_peer_client (--peers A,B,... | --servers A:PORT,B:PORT,...) [--domain D] [--seconds S]\n");
  return 2;
}

struct Options {
  std::vector<std::string> peers, servers;
  int domain = std::getenv("HX_DOMAIN") ? std::atoi(std::getenv("HX_DOMAIN")) : 0;
  double seconds = 5.0;
};

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return false;
    if (a == "--peers") o.peers = split(argv[++i]);
    else if (a == "--servers") o.servers = split(argv[++i]);
    else if (a == "--domain") o.domain = std::atoi(argv[++i]);
    else if (a == "--seconds") o.seconds = std::atof(argv[++i]);
    else return false;
  }
  if (o.peers.empty() == o.servers.empty()) return false;
  for (const std::string& server : o.servers)
    if (server.find(':') == std::string::npos) return false;
  return true;
}

/// UDP on every interface, no multicast: the metatraffic unicast locator
/// 0.0.0.0 stands for every interface, and an explicit list keeps Fast DDS
/// from adding its multicast default. Peers, or the discovery servers as a client.
fdds::DomainParticipantQos participant_qos(const Options& o) {
  fdds::DomainParticipantQos qos;
  qos.name("peer_client");
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  auto& builtin = qos.wire_protocol().builtin;
  builtin.metatrafficUnicastLocatorList.push_back(udp("0.0.0.0", 0));
  for (const std::string& p : o.peers) builtin.initialPeersList.push_back(udp(p, 0));
  if (o.servers.empty()) return qos;
  builtin.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
  for (std::size_t id = 0; id < o.servers.size(); ++id) {
    const std::size_t colon = o.servers[id].find(':');
    rtps::RemoteServerAttributes server;
    char prefix[64];
    std::snprintf(prefix, sizeof(prefix), "44.53.%02zx.5f.45.50.52.4f.53.49.4d.41", id);  // fast-discovery-server -i id
    std::istringstream(prefix) >> server.guidPrefix;
    server.metatrafficUnicastLocatorList.push_back(
        udp(o.servers[id].substr(0, colon), static_cast<uint32_t>(std::atoi(o.servers[id].c_str() + colon + 1))));
    builtin.discovery_config.m_DiscoveryServers.push_back(server);
  }
  return qos;
}

fdds::DataReader* cable_state_reader(fdds::DomainParticipant* participant) {
  fdds::TypeSupport type(new hx::CableStatePubSubType());
  type.register_type(participant);
  fdds::Topic* topic = participant->create_topic("hx/cable/a/state", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;  // the writer's (control_fast)
  rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  rq.history().depth = 16;
  return subscriber->create_datareader(topic, rq);
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// Discovery first (through the servers it can take a few of their sync
/// periods; once in a CI run no sample came in the whole window), up to
/// 15 s, said apart from the count. Returns the seconds it took, < 0: none matched.
double wait_for_writer(fdds::DataReader* reader) {
  const auto created = std::chrono::steady_clock::now();
  fdds::SubscriptionMatchedStatus matched;
  while (reader->get_subscription_matched_status(matched) == ReturnCode_t::RETCODE_OK && matched.current_count == 0 &&
         seconds_since(created) < 15.0)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (matched.current_count == 0) {
    std::printf("peer_client: no writer of hx/cable/a/state matched in %.1f s\n", seconds_since(created));
    return -1.0;
  }
  return seconds_since(created);
}

/// Counts the samples of `seconds` and prints them; the number received.
unsigned long long count_samples(fdds::DataReader* reader, double seconds, double matched_s) {
  unsigned long long received = 0, first_seq = 0, last_seq = 0;
  std::string source;
  const auto start = std::chrono::steady_clock::now();
  double first_s = -1.0;
  while (seconds_since(start) < seconds) {
    hx::CableState sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (received++ == 0) {
        first_seq = sample.header().seq();
        first_s = seconds_since(start);
      }
      last_seq = sample.header().seq();
      source = sample.header().source();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::printf("peer_client: matched after %.2f s; %llu samples of hx/cable/a/state from '%s' (seq %llu..%llu), first after "
              "%.2f s\n",
              matched_s, received, source.c_str(), first_seq, last_seq, first_s);
  return received;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (!parse(argc, argv, options)) return usage();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* participant = factory->create_participant(options.domain, participant_qos(options));
  if (!participant) {
    std::fprintf(stderr, "hx_peer_client: cannot create a participant\n");
    return 1;
  }
  fdds::DataReader* reader = cable_state_reader(participant);
  const double matched_s = wait_for_writer(reader);
  const unsigned long long received = matched_s < 0.0 ? 0 : count_samples(reader, options.seconds, matched_s);
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return received > 0 ? 0 : 1;
}
