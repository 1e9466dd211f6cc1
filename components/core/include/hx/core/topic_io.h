// Typed DDS writer and reader wrappers (RAII).
//
//   hx::Writer<hx::CableStatePubSubType> out(participant, "hx/cable/{platform}/state", "control_fast", "cable_gw");
//   out.write(sample);            // fills header.seq, header.stamp_ns, header.source
//
//   hx::Wakeup wakeup;            // optional: lets the node thread sleep until data
//   hx::Reader<hx::CableCommandPubSubType> in(participant, "hx/cable/{platform}/command", "control_fast", &wakeup);
//   if (in.take_latest(command)) { ... }
//
// Middleware threads do no work: the reader's listener only counts events and
// signals the Wakeup; samples are taken by the node's own thread.
#pragma once

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <type_traits>
#include <utility>

#include "hx/core/clock.h"
#include "hx/core/deadline_watch.h"
#include "hx/core/participant.h"
#include "hx/core/safe_type.h"

namespace hx {

/// A counter-based wake-up: notify() from any thread, wait() on the node's.
/// A hook, when set, runs in the notifying (middleware) thread before a
/// waiter is woken: the Python module's direct callbacks (python/src).
class Wakeup {
 public:
  void notify() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++pending_;
    }
    if (has_hook_.load(std::memory_order_acquire)) {
      std::lock_guard<std::mutex> lock(hook_mutex_);
      if (hook_) hook_();
    }
    cv_.notify_one();
  }
  /// Waits until notified or `timeout` passes; returns true when notified.
  template <class Rep, class Period>
  bool wait_for(std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool notified = cv_.wait_for(lock, timeout, [&] { return pending_ > 0; });
    pending_ = 0;
    return notified;
  }
  /// Sets (or, empty, clears) the hook; returns once no notify() runs the old one.
  void set_hook(std::function<void()> hook) {
    std::lock_guard<std::mutex> lock(hook_mutex_);
    hook_ = std::move(hook);
    has_hook_.store(static_cast<bool>(hook_), std::memory_order_release);
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  uint64_t pending_ = 0;
  std::atomic<bool> has_hook_{false};
  std::mutex hook_mutex_;
  std::function<void()> hook_;
};

/// Reader events counted by the listener (middleware thread, no work done).
/// Deadline misses: those of the DeadlineWatch (deadline_ns > 0: a gap
/// between samples counted when the next arrives, a silence when the owner
/// calls check_deadline), and DDS's for a reader whose QoS has a deadline.
class ReaderEvents : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit ReaderEvents(Wakeup* wakeup, std::atomic<uint64_t>* deadline_sink, int64_t deadline_ns = 0)
      : wakeup_(wakeup), deadline_sink_(deadline_sink), watch_(deadline_ns) {}

  void on_data_available(eprosima::fastdds::dds::DataReader*) override {
    const int64_t now = monotonic_ns();
    if (const uint64_t missed = watch_.sample(now)) count_missed(missed, now);
    last_data_ns.store(now, std::memory_order_relaxed);
    awaiting_first_miss_.store(true, std::memory_order_relaxed);
    if (wakeup_) wakeup_->notify();
  }
  /// A silent writer's deadline misses up to `now_ns` (call now and then
  /// from the owner's thread; the first one after data is timed).
  void check_deadline(int64_t now_ns) {
    const uint64_t missed = watch_.check(now_ns);
    if (missed == 0) return;
    count_missed(missed, now_ns);
    if (awaiting_first_miss_.exchange(false, std::memory_order_relaxed))
      first_miss_after_data_ns.store(now_ns, std::memory_order_relaxed);
  }
  int64_t deadline_ns() const { return watch_.deadline_ns(); }
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&) override {
    const int64_t now = monotonic_ns();
    count_missed(1, now);
    if (awaiting_first_miss_.exchange(false, std::memory_order_relaxed))
      first_miss_after_data_ns.store(now, std::memory_order_relaxed);
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    matched_writers.store(status.current_count, std::memory_order_relaxed);
  }
  void on_sample_lost(eprosima::fastdds::dds::DataReader*,
                      const eprosima::fastdds::dds::SampleLostStatus& status) override {
    samples_lost.store(static_cast<uint64_t>(status.total_count), std::memory_order_relaxed);
  }

  std::atomic<uint64_t> deadline_missed{0};
  std::atomic<int64_t> last_deadline_missed_ns{0};
  /// CLOCK_MONOTONIC of the last data notification, and of the first
  /// deadline miss after it (how soon the reader noticed a silent writer).
  std::atomic<int64_t> last_data_ns{0};
  std::atomic<int64_t> first_miss_after_data_ns{0};
  std::atomic<int32_t> matched_writers{0};
  std::atomic<uint64_t> samples_lost{0};

 private:
  void count_missed(uint64_t missed, int64_t now_ns) {
    deadline_missed.fetch_add(missed, std::memory_order_relaxed);
    last_deadline_missed_ns.store(now_ns, std::memory_order_relaxed);
    if (deadline_sink_) deadline_sink_->fetch_add(missed, std::memory_order_relaxed);
  }

  Wakeup* wakeup_;
  std::atomic<uint64_t>* deadline_sink_;
  DeadlineWatch watch_;
  std::atomic<bool> awaiting_first_miss_{false};
};

namespace detail {
template <class T, class = void>
struct has_header : std::false_type {};
template <class T>
struct has_header<T, std::void_t<decltype(std::declval<T&>().header())>> : std::true_type {};
}  // namespace detail

template <class PubSubType>
class Writer {
 public:
  using Data = typename PubSubType::type;

  Writer(Participant& participant, const std::string& topic_name, const std::string& qos_profile,
         const std::string& source)
      : Writer(participant, topic_name, participant.writer_qos(qos_profile), source) {}
  /// With explicit QoS (e.g. a profile's QoS with data-sharing turned off).
  Writer(Participant& participant, const std::string& topic_name, const eprosima::fastdds::dds::DataWriterQos& qos,
         const std::string& source)
      : participant_(participant) {
    eprosima::fastdds::dds::Topic& topic =
        participant.topic(topic_name, eprosima::fastdds::dds::TypeSupport(new SafeType<PubSubType>()));
    writer_ = participant.publisher().create_datawriter(&topic, qos);
    if (!writer_) throw DdsError("cannot create a writer on '" + topic_name + "'");
    source_ = source;
  }
  ~Writer() {
    if (writer_) participant_.publisher().delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Stamps the header (seq + 1, stamp_ns = acquisition time, default now,
  /// source) and writes. Returns false when DDS refused the sample. A type
  /// without a SampleHeader (Foxglove's schemas: idl/hx/foxglove.idl) is
  /// written as it is; last_seq() still counts it.
  bool write(Data& sample, int64_t stamp_ns = 0) {
    ++seq_;
    if constexpr (detail::has_header<Data>::value) {
      sample.header().seq(seq_);
      sample.header().stamp_ns(stamp_ns != 0 ? stamp_ns : realtime_ns());
      sample.header().source(source_);
    }
    return writer_->write(&sample);
  }
  /// As write(), naming the sample it answers (`answered`, the input's
  /// Received::sample): the reader of the answer sees it as
  /// Received::answers, and a gateway refuses a command answering another
  /// writer's state (GatewayCore::meant_for_this_device).
  bool write_answering(Data& sample, const eprosima::fastrtps::rtps::SampleIdentity& answered, int64_t stamp_ns = 0) {
    ++seq_;
    if constexpr (detail::has_header<Data>::value) {
      sample.header().seq(seq_);
      sample.header().stamp_ns(stamp_ns != 0 ? stamp_ns : realtime_ns());
      sample.header().source(source_);
    }
    eprosima::fastrtps::rtps::WriteParams params;
    params.related_sample_identity(answered);
    return writer_->write(&sample, params);
  }
  /// Its DDS identity (what an answer's Received::answers names).
  eprosima::fastrtps::rtps::GUID_t guid() const { return writer_->guid(); }
  /// For a latched topic: writes `sample` again when more readers matched
  /// than at the last call (a late joiner's transient-local delivery was
  /// seen to go missing once in ~10 launches). Returns the readers matched.
  int write_again_for_new_readers(Data& sample) {
    const int readers = matched_readers();
    if (readers > readers_seen_) write(sample);
    readers_seen_ = readers;
    return readers;
  }
  uint64_t last_seq() const { return seq_; }
  int matched_readers() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }
  eprosima::fastdds::dds::DataWriter& dds() { return *writer_; }

 private:
  Participant& participant_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  eprosima::fastrtps::fixed_string<64> source_;
  uint64_t seq_ = 0;
  int readers_seen_ = 0;  // write_again_for_new_readers
};

template <class PubSubType>
class Reader {
 public:
  using Data = typename PubSubType::type;

  /// Watches the profile's deadline (input_deadline_ns): a silence is
  /// counted when the owner calls check_deadline().
  Reader(Participant& participant, const std::string& topic_name, const std::string& qos_profile,
         Wakeup* wakeup = nullptr, std::atomic<uint64_t>* deadline_sink = nullptr)
      : Reader(participant, topic_name, participant.reader_qos(qos_profile), wakeup, deadline_sink,
               input_deadline_ns(qos_profile)) {}
  /// With explicit QoS (e.g. a profile's QoS with data-sharing turned off),
  /// watching `deadline_ns` (0: none; a deadline in `qos` is DDS's to watch).
  Reader(Participant& participant, const std::string& topic_name, const eprosima::fastdds::dds::DataReaderQos& qos,
         Wakeup* wakeup = nullptr, std::atomic<uint64_t>* deadline_sink = nullptr, int64_t deadline_ns = 0)
      : participant_(participant), events_(wakeup, deadline_sink, deadline_ns) {
    eprosima::fastdds::dds::Topic& topic =
        participant.topic(topic_name, eprosima::fastdds::dds::TypeSupport(new SafeType<PubSubType>()));
    reader_ = participant.subscriber().create_datareader(&topic, qos, &events_,
                                                         eprosima::fastdds::dds::StatusMask::all());
    if (!reader_) throw DdsError("cannot create a reader on '" + topic_name + "'");
  }
  ~Reader() {
    if (reader_) {
      reader_->set_listener(nullptr);
      participant_.subscriber().delete_datareader(reader_);
    }
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Takes every available sample into `out`, keeping the newest. Returns
  /// true when at least one valid sample was taken.
  bool take_latest(Data& out) {
    bool any = false;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&out_scratch_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      out = out_scratch_;
      any = true;
    }
    return any;
  }
  /// Takes one sample; false when none is available.
  bool take_next(Data& out) {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) return true;
    }
    return false;
  }

  /// Counts a silent writer's deadline misses up to now (hx/core/deadline_watch.h).
  void check_deadline() { events_.check_deadline(monotonic_ns()); }
  uint64_t deadline_missed() const { return events_.deadline_missed.load(std::memory_order_relaxed); }
  int64_t last_deadline_missed_ns() const { return events_.last_deadline_missed_ns.load(std::memory_order_relaxed); }
  int matched_writers() const { return events_.matched_writers.load(std::memory_order_relaxed); }
  const ReaderEvents& events() const { return events_; }
  eprosima::fastdds::dds::DataReader& dds() { return *reader_; }

 private:
  Participant& participant_;
  ReaderEvents events_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  Data out_scratch_;
};

}  // namespace hx
