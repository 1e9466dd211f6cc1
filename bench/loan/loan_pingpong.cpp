// Do zero-copy loans pay off on a 1 kHz data-sharing topic? The bare Fast
// DDS 2.9 pair of ../shared/dds/anchor (answering inside on_data_available),
// with a fourth mode, "loan": data-sharing, and every sample written from a
// loaned buffer (DataWriter::loan_sample) and read in place (take() with
// loaned sequences, no copy out). The Ping type is plain (no strings), as a
// loan needs. hx's own types carry a string<64> source in their header and
// are not plain: bench/loan/build.sh, docs/performance.md ("Loans").
//   loan_pingpong pong|ping udp|shm|ds|loan [SECONDS [DOMAIN]]   (domain 91 by default)
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/rtps/common/Locator.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>
#include <vector>

#include "PingPubSubTypes.h"

using namespace eprosima::fastdds::dds;
using namespace eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::IPLocator;

static int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Echo : DataReaderListener {
  DataWriter* out = nullptr;
  bool is_pong = false;
  std::vector<int64_t>* rtts = nullptr;
  std::atomic<uint64_t> last_seq{0};
  bool loan = false;
  void on_data_available(DataReader* r) override {
    if (loan) return take_loaned(r);
    Ping p;
    SampleInfo info;
    while (r->take_next_sample(&p, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (is_pong) {
        out->write(&p);
      } else {
        rtts->push_back(now_ns() - p.t_ns());
        last_seq = p.seq();
      }
    }
  }
  // Read in place, answer from a loaned buffer.
  void take_loaned(DataReader* r) {
    eprosima::fastdds::dds::LoanableSequence<Ping> data;
    SampleInfoSeq infos;
    while (r->take(data, infos, 1) == ReturnCode_t::RETCODE_OK) {
      for (LoanableCollection::size_type i = 0; i < infos.length(); ++i) {
        if (!infos[i].valid_data) continue;
        const Ping& p = data[i];
        if (is_pong) {
          void* buffer = nullptr;
          if (out->loan_sample(buffer) != ReturnCode_t::RETCODE_OK) continue;
          Ping* answer = static_cast<Ping*>(buffer);
          answer->seq(p.seq());
          answer->t_ns(p.t_ns());
          out->write(answer);
        } else {
          rtts->push_back(now_ns() - p.t_ns());
          last_seq = p.seq();
        }
      }
      r->return_loan(data, infos);
    }
  }
};

int main(int argc, char** argv) {
  if (argc < 3) { std::fprintf(stderr, "usage: %s pong|ping udp|shm|ds [SECONDS]\n", argv[0]); return 2; }
  const bool pong = std::strcmp(argv[1], "pong") == 0;
  const std::string mode = argv[2];
  const int seconds = argc > 3 ? std::atoi(argv[3]) : 10;
  DomainParticipantQos pq;
  pq.transport().use_builtin_transports = false;
  auto udp = std::make_shared<UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back("127.0.0.1");
  pq.transport().user_transports.push_back(udp);
  if (mode != "udp") pq.transport().user_transports.push_back(std::make_shared<SharedMemTransportDescriptor>());
  Locator_t peer;
  IPLocator::setIPv4(peer, 127, 0, 0, 1);
  pq.wire_protocol().builtin.initialPeersList.push_back(peer);
  Locator_t meta;
  IPLocator::setIPv4(meta, 127, 0, 0, 1);
  pq.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(meta);
  const int domain = argc > 4 ? std::atoi(argv[4]) : 91;
  DomainParticipant* part = DomainParticipantFactory::get_instance()->create_participant(domain, pq);
  TypeSupport type(new PingPubSubType());
  type.register_type(part);
  Topic* t_ping = part->create_topic("pp/ping", type.get_type_name(), TOPIC_QOS_DEFAULT);
  Topic* t_pong = part->create_topic("pp/pong", type.get_type_name(), TOPIC_QOS_DEFAULT);
  Publisher* pub = part->create_publisher(PUBLISHER_QOS_DEFAULT);
  Subscriber* sub = part->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  DataWriterQos wq = DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
  wq.history().kind = KEEP_LAST_HISTORY_QOS;
  wq.history().depth = 1;
  DataReaderQos rq = DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
  rq.history().kind = KEEP_LAST_HISTORY_QOS;
  rq.history().depth = 1;
  if (mode == "ds" || mode == "loan") {
    wq.data_sharing().automatic();
    rq.data_sharing().automatic();
  } else {
    wq.data_sharing().off();
    rq.data_sharing().off();
  }
  DataWriter* w = pub->create_datawriter(pong ? t_pong : t_ping, wq);
  Echo echo;
  std::vector<int64_t> rtts;
  rtts.reserve(seconds * 1000 + 100);
  echo.out = w;
  echo.is_pong = pong;
  echo.loan = mode == "loan";
  echo.rtts = &rtts;
  DataReader* r = sub->create_datareader(pong ? t_ping : t_pong, rq, &echo);
  (void)r;
  if (pong) {
    std::this_thread::sleep_for(std::chrono::seconds(seconds + 5));
  } else {
    std::this_thread::sleep_for(std::chrono::seconds(2));  // discovery
    Ping p;
    const int64_t start = now_ns();
    for (int i = 0; i < seconds * 1000; ++i) {
      const int64_t next = start + int64_t(i) * 1000000;
      while (now_ns() < next) std::this_thread::sleep_for(std::chrono::microseconds(50));
      if (mode == "loan") {
        void* buffer = nullptr;
        if (w->loan_sample(buffer) != ReturnCode_t::RETCODE_OK) continue;
        Ping* loaned = static_cast<Ping*>(buffer);
        loaned->seq(i + 1);
        loaned->t_ns(now_ns());
        w->write(loaned);
        continue;
      }
      p.seq(i + 1);
      p.t_ns(now_ns());
      w->write(&p);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::vector<int64_t> s = rtts;
    std::sort(s.begin(), s.end());
    auto pct = [&](double q) { return s.empty() ? 0.0 : s[std::min(s.size() - 1, size_t(q * s.size()))] / 1e3; };
    std::printf("{\"mode\":\"%s\",\"sent\":%d,\"answered\":%zu,\"rtt_p50_us\":%.1f,\"rtt_p99_us\":%.1f,\"rtt_p999_us\":%.1f}\n",
                mode.c_str(), seconds * 1000, s.size(), pct(0.5), pct(0.99), pct(0.999));
  }
  part->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(part);
  return 0;
}
