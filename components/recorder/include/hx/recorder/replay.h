#pragma once
// The DDS-free half of `hx replay`: which messages to send and when.
//
//   ReplaySchedule schedule(first_log_time_ns, monotonic_ns() + lead_ns, rate);
//   wait_until(schedule.deadline_ns(message.log_time_ns), spin_ns);  // then write
//
// Deadlines are absolute (CLOCK_MONOTONIC): the k-th message is due at
// start + (log_time_k - log_time_first) / rate, so errors never accumulate.

#include <atomic>
#include <condition_variable>
#include <optional>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hx/recorder/mcap_reader.h"

namespace hx::recorder {

/// True when `topic` matches one of `patterns` (shell globs: *, ?, [..]) or when
/// `patterns` is empty.
bool topic_selected(const std::string& topic, const std::vector<std::string>& patterns);

class ReplaySchedule {
 public:
  /// `rate` > 0: 2 plays twice as fast. Throws std::invalid_argument otherwise.
  ReplaySchedule(uint64_t first_log_time_ns, int64_t start_monotonic_ns, double rate);
  /// When the message logged at `log_time_ns` is due (CLOCK_MONOTONIC ns).
  int64_t deadline_ns(uint64_t log_time_ns) const;
  /// Restarts at `start_monotonic_ns` (for --loop).
  void restart(int64_t start_monotonic_ns) { start_ns_ = start_monotonic_ns; }
  /// From now on the message logged at `log_time_ns` is due at
  /// `monotonic_ns`, and later ones `rate` times faster than recorded (after
  /// a pause, a step or a change of rate). Throws std::invalid_argument for a
  /// rate that is not positive.
  void rebase(uint64_t log_time_ns, int64_t monotonic_ns, double rate);
  double rate() const { return rate_; }

 private:
  uint64_t first_log_time_ns_;
  int64_t start_ns_;
  double rate_;
};

/// What a running replay is asked to do (keys, hx/replay/control).
struct ReplayRequest {
  enum class Kind { kPause, kResume, kToggle, kStepMessage, kStepPeriod, kSeek, kRate, kQuit };
  Kind kind = Kind::kPause;
  double value = 0.0;  ///< kStepPeriod: seconds (0: the fastest topic's period); kSeek: s from the start; kRate
  uint64_t ticket = 0;  ///< 1, 2, ... in posting order (set by ReplayRequests::post)
};

/// The request a key stands for (space pause/resume, '.' one message, 's'
/// one period, '+'/'-' rate x2 / /2, ']'/'[' seek +-1 s, '}'/'{' +-10 s,
/// '0' the start, 'q' quit). `position_s` and `rate` are where the replay is.
std::optional<ReplayRequest> request_for_key(char key, double position_s, double rate);
/// "space pause/resume, . step ..." for the start-up line.
const char* replay_keys_help();

/// Requests in arrival order, from any thread; the sending thread checks
/// pending() (one atomic load) before each message.
class ReplayRequests {
 public:
  /// Returns the request's ticket.
  uint64_t post(ReplayRequest request);
  bool pending() const { return pending_.load(std::memory_order_acquire); }
  std::vector<ReplayRequest> take();
  /// Waits until a request is pending or `timeout_ns` passed; returns pending().
  bool wait_for(int64_t timeout_ns);

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<ReplayRequest> queue_;
  uint64_t tickets_ = 0;
  std::atomic<bool> pending_{false};
};

/// Sleeps until `deadline_ns` (CLOCK_MONOTONIC): clock_nanosleep(TIMER_ABSTIME) to
/// `spin_ns` before it, then busy-waits. Returns the time it returned at (before
/// the deadline only when a signal interrupted the sleep).
int64_t wait_until(int64_t deadline_ns, int64_t spin_ns);

/// Send-time errors (actual - due), exact percentiles.
class TimingErrors {
 public:
  void reserve(std::size_t n) { errors_ns_.reserve(n); }
  void add(int64_t error_ns) { errors_ns_.push_back(error_ns); }
  std::size_t count() const { return errors_ns_.size(); }
  /// Percentile p in [0, 1] of |error| (nearest rank), ns; 0 when empty.
  int64_t percentile_abs_ns(double p) const;
  int64_t max_abs_ns() const { return percentile_abs_ns(1.0); }
  /// "{"count":N,"p50_us":..,"p99_us":..,"max_us":..}"
  std::string to_json() const;

 private:
  std::vector<int64_t> errors_ns_;
};

/// One message copied out of the file.
struct PrefetchedMessage {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0;
  uint64_t publish_time_ns = 0;
  std::vector<uint8_t> bytes;
};

/// Reads messages in log-time order on a thread of its own, up to `capacity`
/// messages or `byte_budget` payload bytes ahead, so that chunk
/// decompression never delays a send deadline. Refills in batches: once
/// full, the reader thread sleeps until half of the ring has been consumed
/// (not once per message: each wake-up next to the sender cost timing), and
/// wait_until_filled() lets the caller start only when the ring is full or
/// the file read, so a recording that fits is replayed with no reading at
/// all during the sends. Slots are reused: no allocation once they have grown.
class MessagePrefetcher {
 public:
  using Filter = std::function<bool(const MessageView&)>;
  /// `reader` must outlive the prefetcher; `keep` selects messages (all when empty).
  MessagePrefetcher(McapReader& reader, Filter keep, std::size_t capacity = 4096,
                    std::size_t byte_budget = std::size_t{256} << 20);
  /// Blocks until the ring is full (or over the byte budget) or the file is read.
  void wait_until_filled();
  /// Stops the reading thread and joins it.
  ~MessagePrefetcher();
  MessagePrefetcher(const MessagePrefetcher&) = delete;
  MessagePrefetcher& operator=(const MessagePrefetcher&) = delete;

  /// The next message, valid until the next call; nullptr at the end.
  const PrefetchedMessage* next();

 private:
  void produce(McapReader& reader, const Filter& keep);

  std::vector<PrefetchedMessage> slots_;
  std::mutex mutex_;
  std::condition_variable not_empty_, not_full_;
  std::size_t head_ = 0;   // next slot to hand out
  std::size_t count_ = 0;  // filled slots (the one handed out last included while held)
  std::size_t bytes_ = 0;  // payload bytes in the filled slots
  std::size_t byte_budget_;
  bool producer_waiting_ = false;  // full: sleeps until the low watermark
  bool holding_ = false;
  bool done_ = false;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace hx::recorder
