#pragma once
// The player of `hx replay`: republishes a recording's messages with the
// original spacing in time, message k at the absolute deadline
// start + (log_time_k - log_time_first) / rate (ReplaySchedule, then
// wait_until: clock_nanosleep and a busy-wait of the last spin_us), acting
// on pause, step, rate, seek and quit (PlaybackControl) before each message;
// or, replaying into a component in --lockstep, as fast as the component
// answers (ComponentReplay, hx/recorder/lockstep.h).
//
//   PlaybackControl control(rate);
//   Player player(reader, plan, control, sink, options, log);
//   PlayerResult result = player.run(progress);
//
// DDS-free: the messages go to a ReplaySink (hx replay: one RawWriter per
// recorded writer), so player_test runs it against a recording in memory.
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>

#include "hx/recorder/mcap_reader.h"
#include "hx/recorder/replay.h"
#include "hx/recorder/replay_setup.h"

namespace hx::recorder {

class ComponentReplay;

/// Pause, step, rate, seek and quit, as asked by keys or hx/replay/control
/// (posted to `requests` from any thread); the sending thread consults it
/// before each message.
class PlaybackControl {
 public:
  explicit PlaybackControl(double initial_rate, std::ostream* log = nullptr) : rate(initial_rate), log_(log) {}

  ReplayRequests requests;
  double rate;
  bool paused = false;
  uint64_t step_messages = 0;  ///< paused: messages still to send at once
  uint64_t step_until_ns = 0;  ///< paused: send at once while the log time is below this (0: none)
  double period_s = 0.001;     ///< the fastest replayed topic's period (a "period" step)
  std::atomic<uint64_t> position_ns{0};  ///< log time of the last message sent
  std::atomic<double> shown_rate{1.0};
  std::atomic<bool> shown_paused{false};
  /// The last request (ticket) taken and acted on: hx/replay/state is sent once it is.
  std::atomic<uint64_t> handled{0};
  void mark_handled() { handled.store(taken_, std::memory_order_release); }

  struct Decision {
    bool quit = false;
    std::optional<uint64_t> seek_ns;  ///< from the first message of the recording
    bool rebase = false;              ///< the schedule restarts at this message, now
    bool stepping = false;            ///< send at once (paused, stepping)
  };
  /// Before the message logged at `log_time_ns`: acts on the requests and,
  /// while paused, waits (saying where it is with `publish`).
  Decision before(uint64_t log_time_ns, const std::function<void()>& publish);
  void after_send(uint64_t log_time_ns) {
    position_ns.store(log_time_ns);
    if (step_messages > 0) --step_messages;
  }

 private:
  void apply(const ReplayRequest& r, uint64_t log_time_ns, Decision& d);
  uint64_t taken_ = 0;
  std::ostream* log_;  // a rate out of range is said there
};

/// Where the replayed messages go.
class ReplaySink {
 public:
  virtual ~ReplaySink() = default;
  /// Sends one message; false when the write was refused.
  virtual bool send(const PrefetchedMessage& message) = 0;
  /// Where the replay is (hx/replay/state): after each message, a seek, and while paused.
  virtual void position(uint64_t log_time_ns, uint64_t sent, uint32_t pass) {}
};

struct PlayerOptions {
  bool loop = false;               ///< start again at the end, until stopped
  double spin_us = 300.0;          ///< busy-wait this long before each deadline
  ComponentReplay* component = nullptr;  ///< replay into a component (--compare)
  bool lockstep = false;           ///< with `component`: as fast as it answers
};

/// Once a second, for the progress line.
struct PlayerProgress {
  double at_s = 0.0;    ///< from the first message of the recording
  double span_s = 0.0;  ///< of the replayed window
  double percent = 0.0;
  uint64_t sent = 0;
  double rate = 1.0;
  bool paused = false;
  uint32_t pass = 1;
};

struct PlayerResult {
  uint64_t sent = 0;
  uint64_t failed = 0;  ///< writes refused
  uint32_t passes = 0;
  double elapsed_s = 0.0;
  TimingErrors errors;       ///< send time - deadline (on the recorded timing)
  TimingErrors write_times;  ///< how long each write took
};

class Player {
 public:
  /// All must outlive the player; notes (a seek ignored) go to `log`.
  Player(McapReader& reader, const ReplayPlan& plan, PlaybackControl& control, ReplaySink& sink, PlayerOptions options,
         std::ostream& log);
  /// Plays the window once (or, with loop, until stop_flag() or a quit);
  /// `progress`, when set, once a second.
  PlayerResult run(const std::function<void(const PlayerProgress&)>& progress = {});

 private:
  enum class PassEnd { kEnd, kSeek, kStopped };
  PassEnd play_pass(uint64_t pass_start_ns, uint64_t& seek_to_ns, const std::function<void(const PlayerProgress&)>& progress);
  /// On the recorded timing: false when the message is put back (a control
  /// came while waiting) or the wait was interrupted (`interrupted`).
  bool send_on_time(const PrefetchedMessage& m, ReplaySchedule& schedule, int64_t& now, bool& interrupted);
  void send(const PrefetchedMessage& m);
  PlayerProgress progress_at(uint64_t log_time_ns) const;

  McapReader& reader_;
  const ReplayPlan& plan_;
  PlaybackControl& control_;
  ReplaySink& sink_;
  const PlayerOptions options_;
  std::ostream& log_;
  PlayerResult result_;
  std::optional<PrefetchedMessage> again_;  // put back: a control came while waiting for it
  PrefetchedMessage again_current_;
};

}  // namespace hx::recorder
