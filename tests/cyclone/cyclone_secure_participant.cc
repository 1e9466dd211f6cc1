// A client of another vendor, Eclipse Cyclone DDS 0.10 (Debian's
// cyclonedds-dev), for tests/cyclone_security_test.cc: one participant on
// DOMAIN, its DDS Security configured by $CYCLONEDDS_URI (the test writes
// that file from an hx identity), and what it sees of the others within
// SECONDS. Prints one JSON line:
//
//   {"participant":true,"remote_participants":1,"remote_topics":["hx/cable/state"]}
//   {"participant":false,"error":"Error"}          (exit 1: e.g. a document it cannot parse)
//
// A secure participant's SPDP announcement is seen before any handshake, so
// remote_participants counts strangers too. The endpoints (remote_topics)
// come through discovery that the hx governance encrypts: Cyclone learns
// them only once the authentication handshake and the key exchange with
// that participant are done.
//
//   hx_cyclone_secure_participant DOMAIN SECONDS
#include <dds/dds.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>

namespace {

/// Calls `visit` with each valid sample that the builtin-topic `reader` has, and takes them.
template <typename Sample, typename Visit>
void take_each(dds_entity_t reader, Visit visit) {
  void* samples[16] = {};
  dds_sample_info_t infos[16];
  const int n = dds_take(reader, samples, infos, 16, 16);
  for (int i = 0; i < n; ++i)
    if (infos[i].valid_data) visit(*static_cast<const Sample*>(samples[i]));
  if (n > 0) dds_return_loan(reader, samples, n);
}

bool same_guid(const dds_guid_t& a, const dds_guid_t& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string json_list(const std::set<std::string>& items) {
  std::string out = "[";
  for (const std::string& item : items) out += (out.size() > 1 ? ",\"" : "\"") + item + "\"";
  return out + "]";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s DOMAIN SECONDS (security from $CYCLONEDDS_URI)\n", argv[0]);
    return 2;
  }
  const dds_entity_t participant = dds_create_participant(static_cast<dds_domainid_t>(std::atoi(argv[1])), nullptr, nullptr);
  if (participant < 0) {
    std::printf("{\"participant\":false,\"error\":\"%s\"}\n", dds_strretcode(participant));
    return 1;
  }
  dds_guid_t self;
  dds_get_guid(participant, &self);
  const dds_entity_t participants = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
  const dds_entity_t publications = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  const dds_entity_t subscriptions = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
  std::set<std::string> remote_participants, remote_topics;
  const dds_time_t end = dds_time() + static_cast<dds_duration_t>(std::atof(argv[2]) * 1e9);
  // The participants other than this one, and the topics of their endpoints.
  auto participant_seen = [&](const dds_builtintopic_participant_t& p) {
    if (!same_guid(p.key, self)) remote_participants.insert(std::string(reinterpret_cast<const char*>(p.key.v), 16));
  };
  auto endpoint_seen = [&](const dds_builtintopic_endpoint_t& e) {
    if (!same_guid(e.participant_key, self) && e.topic_name) remote_topics.insert(e.topic_name);
  };
  do {
    take_each<dds_builtintopic_participant_t>(participants, participant_seen);
    take_each<dds_builtintopic_endpoint_t>(publications, endpoint_seen);
    take_each<dds_builtintopic_endpoint_t>(subscriptions, endpoint_seen);
    dds_sleepfor(DDS_MSECS(100));
  } while (dds_time() < end);
  std::printf("{\"participant\":true,\"remote_participants\":%zu,\"remote_topics\":%s}\n", remote_participants.size(),
              json_list(remote_topics).c_str());
  dds_delete(participant);
  return 0;
}
