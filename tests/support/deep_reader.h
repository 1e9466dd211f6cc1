// Reader QoS for a test that judges a running lab by every sample it reads.
#pragma once

#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <string>
#include <vector>

#include "hx/core/participant.h"
#include "hx/core/topic_io.h"

namespace hx::test {

/// `profile`'s reader QoS with a deep history and no data-sharing. A 1 kHz
/// keep-last-1 topic read by a test process under normal scheduling loses
/// every sample the writer sends while the test is descheduled (the lab's
/// loops run SCHED_FIFO and take most of this 2-core machine: CI saw a test
/// get 8,605 of the 20,000 sim-truth samples of its 20 s), and a
/// data-sharing writer overwrites its own pool; over the shared-memory
/// transport the samples queue in this reader's history instead. Observing
/// at a higher priority would not do: the test's own readers then take
/// their CPU from the lab (glove_on_platform_test's resting fingertips
/// moved 0.09-0.13 mm instead of 0.04-0.05).
inline eprosima::fastdds::dds::DataReaderQos recording_qos(Participant& participant,
                                                           const std::string& profile = "control_fast",
                                                           int depth = 8192) {
  auto qos = participant.reader_qos(profile);
  qos.history().depth = depth;
  qos.resource_limits().max_samples = depth;
  qos.resource_limits().max_samples_per_instance = depth;
  qos.data_sharing().off();
  return qos;
}

/// Every sample of one topic in the order taken, through a deep reader
/// (recording_qos): a test's record of a running lab.
template <typename PubSubType>
class Recorded {
 public:
  Recorded(Participant& participant, const std::string& topic, Wakeup* wakeup,
           const std::string& profile = "control_fast")
      : reader_(participant, topic, recording_qos(participant, profile), wakeup) {}
  /// Takes every sample waiting into `all`.
  void drain() {
    while (reader_.take_next(sample_)) all.push_back(sample_);
  }
  std::vector<typename PubSubType::type> all;

 private:
  Reader<PubSubType> reader_;
  typename PubSubType::type sample_;
};

}  // namespace hx::test
