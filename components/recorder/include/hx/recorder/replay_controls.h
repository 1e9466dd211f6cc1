#pragma once
// What drives a running `hx replay` besides the recording: hx/replay/control
// in and hx/replay/state out (ControlChannel), and the keys of
// replay_keys_help() on a terminal (TerminalKeys). Both post requests to a
// PlaybackControl (hx/recorder/player.h) from a thread of their own; the
// sending thread acts on them before its next message.
#include <termios.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"
#include "hx/recorder/player.h"

namespace hx::recorder {

/// hx/replay/control in, hx/replay/state out (10 Hz, and as soon as a
/// control was acted on), on a thread of its own. A control stamped before
/// this replay started is ignored: the topic is transient local, so a late
/// joiner would otherwise get old ones. The position comes from the
/// sending thread through update() (ReplayWriters::report_positions_to()).
class ControlChannel {
 public:
  /// `first_ns`, `end_ns`: log times of the recording's first message and of the window's end.
  ControlChannel(Participant& participant, PlaybackControl& control, uint64_t first_ns, uint64_t end_ns);
  /// Publishes the last position and waits (up to 0.5 s) for it to be acknowledged.
  ~ControlChannel();
  ControlChannel(const ControlChannel&) = delete;
  ControlChannel& operator=(const ControlChannel&) = delete;
  /// Where the replay is (sending thread; atomics only).
  void update(uint64_t log_time_ns, uint64_t sent, uint32_t pass) {
    position_ns_.store(log_time_ns, std::memory_order_relaxed);
    sent_.store(sent, std::memory_order_relaxed);
    pass_.store(pass, std::memory_order_relaxed);
  }

 private:
  void run();
  void publish();

  PlaybackControl& control_;
  const uint64_t first_ns_;
  const double duration_s_;
  const int64_t started_realtime_ns_;
  Wakeup wakeup_;
  Reader<ReplayControlPubSubType> control_in_;
  Writer<ReplayStatePubSubType> state_out_;
  std::atomic<uint64_t> position_ns_{0}, sent_{0};
  std::atomic<uint32_t> pass_{0};
  uint64_t posted_ = 0, announced_ = 0;  // tickets
  int64_t posted_stamp_ns_ = 0, acted_stamp_ns_ = 0;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

/// The keys of replay_keys_help() on terminal `fd` (raw mode, restored at
/// the end); nothing when `fd` is negative or not a terminal.
class TerminalKeys {
 public:
  /// `first_ns`: log time of the recording's first message (seeks are relative to the position).
  TerminalKeys(PlaybackControl& control, int fd, uint64_t first_ns);
  ~TerminalKeys();
  TerminalKeys(const TerminalKeys&) = delete;
  TerminalKeys& operator=(const TerminalKeys&) = delete;
  bool active() const { return fd_ >= 0; }

 private:
  void run();

  const uint64_t first_ns_;
  PlaybackControl& control_;
  int fd_;
  termios saved_{};
  std::atomic<bool> done_{false};
  std::thread thread_;
};

}  // namespace hx::recorder
