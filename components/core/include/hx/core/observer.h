// An observer of the whole domain, as the recorder and the bridge are: a
// participant of its own (ParticipantRole::kObserver: hx_lab_observer, the
// discovery server's SUPER_CLIENT, so that it learns every endpoint), the
// writers that other participants announce, and raw readers (any type, the
// CDR as received) that its owner opens per (topic, reliability,
// durability) as writers appear, so that each writer is matched as offered.
//
//   hx::Observer observer(node.options().domain, node.name() + "_rx");
//   while (!node.stop_requested()) {
//     observer.wait_for(std::chrono::milliseconds(20));
//     for (const hx::EndpointInfo& w : observer.writer_events())
//       if (w.alive) observer.open(w.topic, w.type, w.reliable, w.transient_local);
//     observer.take([&](const hx::ObservedReader& r, const hx::ObservedSample& s) { ...; return true; });
//   }
//
// Threads: the middleware's discovery callbacks only queue events, and the
// readers' listeners only signal the observer's Wakeup; everything else
// (waiting, discovery, opening, closing, taking) is the owner's one thread.
// The participant has its own listener from the first discovery event: a
// node's runtime participant has none, so an observer never shares it.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hx/core/domain.h"
#include "hx/core/raw.h"

namespace hx {

/// One reader of the observer: every writer of `topic` with this
/// reliability and durability (a best-effort reader also matches reliable
/// writers, whose samples it then takes too; the owner tells them apart by
/// the sample's writer).
struct ObservedReader {
  ObservedReader(uint32_t id, Participant& participant, const std::string& topic, const std::string& type,
                 bool reliable, bool transient_local, Wakeup& wakeup, int keep_last_depth);
  const uint32_t id;  // unique in its observer, never reused
  const std::string topic;
  const std::string type;
  const bool reliable;
  const bool transient_local;
  RawReader reader;
};

/// One sample as taken.
struct ObservedSample {
  const RawSample& payload;  // the CDR, encapsulation header included
  const eprosima::fastrtps::rtps::GUID_t& writer;
  int64_t receive_ns;  // reception time (CLOCK_REALTIME); the take time when the middleware gave none
  int64_t source_ns;   // the writer's source timestamp
};

class Observer {
 public:
  /// Joins `domain` as the observer participant `name`. keep_last_depth:
  /// 0 keeps every sample until taken (the recorder); N > 0 the newest N,
  /// so that an observer that falls behind never holds a reliable writer
  /// back (the bridge). receive_priority > 0: the middleware's receive
  /// threads run at SCHED_FIFO of that priority (when permitted), the
  /// owner's thread as it was: the recorder's, so that a machine busy with
  /// compilers and control loops never starves the threads that take the
  /// samples off the shared-memory ports (a full port drops them). Throws
  /// DdsError.
  Observer(const DomainOptions& domain, const std::string& name, int keep_last_depth = 0, int receive_priority = 0);
  /// Readers first, then the participant.
  ~Observer();
  Observer(const Observer&) = delete;
  Observer& operator=(const Observer&) = delete;

  /// The observer's participant (e.g. for writers of its own).
  Participant& participant() { return *participant_; }

  /// Returns when a reader has data, or after `timeout`.
  void wait_for(std::chrono::milliseconds timeout) { wakeup_.wait_for(timeout); }

  /// The writers that other participants announced (alive) or removed
  /// (!alive) since the last call, in order; readers and the observer's
  /// own writers are left out.
  std::vector<EndpointInfo> writer_events();

  /// The reader of (topic, reliable, transient_local), opened with `type`
  /// when there is none yet. Throws DdsError when DDS refuses it (e.g. a
  /// second type on the same topic name).
  const ObservedReader& open(const std::string& topic, const std::string& type, bool reliable, bool transient_local);
  /// Closes every reader of `topic`.
  void close(const std::string& topic);

  /// Takes every waiting sample of every reader, in the order the readers
  /// were opened, and calls on_sample for each; stops when it returns
  /// false (and then returns false). on_sample may open readers (they are
  /// taken in the same call) but not close them.
  using SampleHandler = std::function<bool(const ObservedReader&, const ObservedSample&)>;
  bool take(const SampleHandler& on_sample);

  /// Samples the middleware reported lost, over every reader open now.
  uint64_t samples_lost() const;
  std::size_t reader_count() const { return readers_.size(); }

 private:
  const int keep_last_depth_;
  DiscoveryMonitor monitor_;
  std::unique_ptr<Participant> participant_;
  std::string own_prefix_;  // the participant's GUID prefix, as in EndpointInfo
  Wakeup wakeup_;
  std::vector<std::unique_ptr<ObservedReader>> readers_;
  uint32_t next_id_ = 1;
  RawSample sample_;
  eprosima::fastdds::dds::SampleInfo info_;
};

}  // namespace hx
