// What drives a running hx replay: see replay_controls.h.
#include "hx/recorder/replay_controls.h"

#include <poll.h>
#include <unistd.h>

#include "hx/core/clock.h"
#include "hx/core/stop.h"

namespace hx::recorder {

ControlChannel::ControlChannel(Participant& participant, PlaybackControl& control, uint64_t first_ns, uint64_t end_ns)
    : control_(control),
      first_ns_(first_ns),
      duration_s_((end_ns - first_ns) * 1e-9),
      started_realtime_ns_(realtime_ns()),
      control_in_(participant, std::string(topics::kReplayControl.name), std::string(topics::kReplayControl.qos_profile),
                  &wakeup_),
      state_out_(participant, std::string(topics::kReplayState.name), std::string(topics::kReplayState.qos_profile),
                 "hx_replay") {
  thread_ = std::thread([this] { run(); });
}

ControlChannel::~ControlChannel() {
  done_.store(true);
  wakeup_.notify();
  thread_.join();
  if (control_.handled.load() >= posted_) acted_stamp_ns_ = posted_stamp_ns_;  // e.g. quit
  publish();  // the last position
  state_out_.dds().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 500'000'000));
}

void ControlChannel::run() {
  using K = ReplayRequest::Kind;
  int64_t next_state = monotonic_ns();
  hx::ReplayControl c;
  while (!done_.load()) {
    wakeup_.wait_for(std::chrono::milliseconds(20));
    while (control_in_.take_next(c)) {
      if (c.header().stamp_ns() < started_realtime_ns_) continue;
      static const K kinds[] = {K::kPause, K::kResume, K::kToggle, K::kStepMessage,
                                K::kStepPeriod, K::kSeek, K::kRate, K::kQuit};
      if (c.command() < sizeof(kinds) / sizeof(kinds[0])) {
        posted_ = control_.requests.post({kinds[c.command()], c.value()});
        posted_stamp_ns_ = c.header().stamp_ns();
      }
    }
    // Where it is as soon as the replay has acted on what came in (then every 100 ms).
    const bool acted = posted_ > announced_ && control_.handled.load(std::memory_order_acquire) >= posted_;
    if (acted) {
      announced_ = posted_;
      acted_stamp_ns_ = posted_stamp_ns_;
    }
    if (acted || monotonic_ns() >= next_state) {
      publish();
      next_state = monotonic_ns() + 100'000'000;
    }
  }
}

void ControlChannel::publish() {
  hx::ReplayState st;
  const uint64_t at = position_ns_.load(std::memory_order_relaxed);
  st.position_s(at > first_ns_ ? (at - first_ns_) * 1e-9 : 0.0);
  st.duration_s(duration_s_);
  st.rate(control_.shown_rate.load());
  st.paused(control_.shown_paused.load());
  st.sent(sent_.load(std::memory_order_relaxed));
  st.pass(pass_.load(std::memory_order_relaxed));
  st.control_stamp_ns(acted_stamp_ns_);
  st.start_ns(static_cast<int64_t>(first_ns_));
  state_out_.write(st);
}

TerminalKeys::TerminalKeys(PlaybackControl& control, int fd, uint64_t first_ns)
    : first_ns_(first_ns), control_(control), fd_(fd) {
  if (fd_ < 0 || !isatty(fd_) || tcgetattr(fd_, &saved_) != 0) {
    fd_ = -1;
    return;
  }
  termios raw = saved_;
  raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
  raw.c_cc[VMIN] = 0;
  raw.c_cc[VTIME] = 0;
  tcsetattr(fd_, TCSANOW, &raw);
  thread_ = std::thread([this] { run(); });
}

TerminalKeys::~TerminalKeys() {
  if (fd_ < 0) return;
  done_.store(true);
  thread_.join();
  tcsetattr(fd_, TCSANOW, &saved_);
}

void TerminalKeys::run() {
  while (!done_.load() && !stop_flag().load()) {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    char key = 0;
    if (read(fd_, &key, 1) != 1) continue;
    const uint64_t at = control_.position_ns.load();
    if (auto r = request_for_key(key, at > first_ns_ ? (at - first_ns_) * 1e-9 : 0.0, control_.shown_rate.load()))
      control_.requests.post(*r);
  }
}

}  // namespace hx::recorder
