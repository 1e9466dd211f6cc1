// The player of hx replay: see player.h.
#include "hx/recorder/player.h"

#include <algorithm>
#include <cmath>

#include "hx/core/clock.h"
#include "hx/core/stop.h"
#include "hx/recorder/lockstep.h"

namespace hx::recorder {

PlaybackControl::Decision PlaybackControl::before(uint64_t log_time_ns, const std::function<void()>& publish) {
  Decision d;
  const bool was_paused = paused;
  for (;;) {
    if (requests.pending())
      for (const ReplayRequest& r : requests.take()) {
        apply(r, log_time_ns, d);
        taken_ = std::max(taken_, r.ticket);
      }
    shown_rate.store(rate);
    shown_paused.store(paused);
    if (d.quit || d.seek_ns || stop_flag().load()) return d;
    if (!paused) break;
    if (step_messages > 0 || (step_until_ns != 0 && log_time_ns < step_until_ns)) {
      d.stepping = true;
      return d;
    }
    step_until_ns = 0;
    mark_handled();
    publish();
    requests.wait_for(100'000'000);
  }
  d.rebase = d.rebase || was_paused;
  return d;
}

void PlaybackControl::apply(const ReplayRequest& r, uint64_t log_time_ns, Decision& d) {
  using K = ReplayRequest::Kind;
  switch (r.kind) {
    case K::kPause: paused = true; break;
    case K::kResume: paused = false; step_messages = 0; step_until_ns = 0; break;
    case K::kToggle: paused = !paused; break;
    case K::kStepMessage:
      paused = true;
      step_messages += r.value >= 1.0 ? static_cast<uint64_t>(r.value) : 1;
      break;
    case K::kStepPeriod:
      paused = true;
      step_until_ns = log_time_ns + static_cast<uint64_t>((r.value > 0 ? r.value : period_s) * 1e9);
      break;
    case K::kSeek: d.seek_ns = static_cast<uint64_t>(std::max(0.0, r.value) * 1e9); break;
    case K::kRate:
      if (r.value >= 0.001 && r.value <= 1000.0 && std::isfinite(r.value)) {
        rate = r.value;
        d.rebase = true;
      } else if (log_) {
        *log_ << "hx replay: rate " << r.value << " ignored (0.001 to 1000)\n";
      }
      break;
    case K::kQuit: d.quit = true; break;
  }
}

Player::Player(McapReader& reader, const ReplayPlan& plan, PlaybackControl& control, ReplaySink& sink,
               PlayerOptions options, std::ostream& log)
    : reader_(reader), plan_(plan), control_(control), sink_(sink), options_(options), log_(log) {
  if (plan_.fastest_period_s > 0.0) control_.period_s = plan_.fastest_period_s;
}

PlayerResult Player::run(const std::function<void(const PlayerProgress&)>& progress) {
  result_ = PlayerResult{};
  result_.errors.reserve(static_cast<std::size_t>(plan_.total_messages));
  result_.write_times.reserve(static_cast<std::size_t>(plan_.total_messages));
  const int64_t replay_start = monotonic_ns();
  uint64_t pass_start_ns = plan_.start_log_ns;
  bool seeking = false;
  for (;;) {
    if (!seeking) ++result_.passes;
    seeking = false;
    uint64_t seek_to_ns = 0;
    const PassEnd end = play_pass(pass_start_ns, seek_to_ns, progress);
    if (end == PassEnd::kSeek && !stop_flag().load()) {
      pass_start_ns = seek_to_ns;
      seeking = true;
      continue;
    }
    if (!options_.loop || stop_flag().load()) break;
    pass_start_ns = plan_.start_log_ns;
  }
  result_.elapsed_s = (monotonic_ns() - replay_start) * 1e-9;
  return std::move(result_);
}

void Player::send(const PrefetchedMessage& m) {
  if (sink_.send(m))
    ++result_.sent;
  else
    ++result_.failed;
  control_.after_send(m.log_time_ns);
  sink_.position(m.log_time_ns, result_.sent, result_.passes);
  control_.mark_handled();
}

PlayerProgress Player::progress_at(uint64_t log_time_ns) const {
  PlayerProgress p;
  p.span_s = (plan_.end_log_ns - plan_.start_log_ns) * 1e-9;
  p.at_s = (log_time_ns - plan_.first_ns) * 1e-9;
  p.percent = p.span_s > 0 ? 100.0 * (log_time_ns - plan_.start_log_ns) * 1e-9 / p.span_s : 100.0;
  p.sent = result_.sent;
  p.rate = control_.rate;
  p.paused = control_.paused;
  p.pass = result_.passes;
  return p;
}

bool Player::send_on_time(const PrefetchedMessage& m, ReplaySchedule& schedule, int64_t& now, bool& interrupted) {
  const int64_t spin_ns = static_cast<int64_t>(options_.spin_us * 1e3);
  const int64_t due = schedule.deadline_ns(m.log_time_ns);
  // A long gap is slept in slices, so that a control is acted on within 20 ms.
  while (due - monotonic_ns() > spin_ns + 20'000'000 && !stop_flag().load())
    if (control_.requests.wait_for(20'000'000)) {
      again_ = m;  // act on it before this message
      return false;
    }
  if (stop_flag().load()) {
    again_ = m;
    return false;
  }
  now = wait_until(due, spin_ns);
  if (now < due) {  // interrupted (Ctrl-C)
    interrupted = true;
    return false;
  }
  result_.errors.add(now - due);
  if (options_.component) options_.component->before_timed_send(m);
  send(m);
  result_.write_times.add(monotonic_ns() - now);
  if (options_.component) options_.component->drain();
  return true;
}

Player::PassEnd Player::play_pass(uint64_t pass_start_ns, uint64_t& seek_to_ns,
                                  const std::function<void(const PlayerProgress&)>& progress) {
  // Read ahead as much as fits (up to 1 M messages, 256 MiB): a recording
  // that fits is in memory before the first send, and a larger one is
  // refilled in batches, so reading rarely runs next to the sends.
  const std::size_t capacity =
      static_cast<std::size_t>(std::clamp<uint64_t>(plan_.total_messages + 1, 4096, uint64_t{1} << 20));
  const uint64_t end_log_ns = plan_.end_log_ns;
  MessagePrefetcher prefetcher(
      reader_,
      [&](const MessageView& m) {
        return plan_.replays(m.channel->id) && m.log_time_ns >= pass_start_ns && m.log_time_ns <= end_log_ns;
      },
      capacity);
  prefetcher.wait_until_filled();
  again_.reset();
  ReplaySchedule schedule(pass_start_ns, monotonic_ns() + 1'000'000, control_.rate);
  int64_t next_progress = monotonic_ns() + 1'000'000'000;
  ComponentReplay* component = options_.component;
  // A message put back and, in lockstep, the messages read past while
  // looking for a held sample come first.
  auto next_message = [&]() -> const PrefetchedMessage* {
    if (again_) {
      again_current_ = std::move(*again_);
      again_.reset();
      return &again_current_;
    }
    if (component)
      if (const PrefetchedMessage* m = component->next_read_past()) return m;
    return prefetcher.next();
  };
  while (const PrefetchedMessage* m = next_message()) {
    if (stop_flag().load()) return PassEnd::kStopped;
    int64_t now = 0;
    const uint64_t log_time_ns = m->log_time_ns;  // m is invalid once more is read (lockstep)
    // Pause, step, rate and seek: before the message is sent.
    const PlaybackControl::Decision decision = control_.before(
        log_time_ns, [&] { sink_.position(control_.position_ns.load(), result_.sent, result_.passes); });
    if (decision.quit) {
      control_.mark_handled();
      stop_flag().store(true);
      return PassEnd::kStopped;
    }
    if (decision.seek_ns) {
      if (component) {
        log_ << "hx replay: seeking is not available with --compare (each input once); ignored\n";
      } else {
        seek_to_ns = std::clamp(plan_.first_ns + *decision.seek_ns, plan_.start_log_ns, plan_.end_log_ns);
        control_.position_ns.store(seek_to_ns);
        sink_.position(seek_to_ns, result_.sent, result_.passes);
        return PassEnd::kSeek;
      }
    }
    if (decision.rebase) schedule.rebase(log_time_ns, monotonic_ns(), control_.rate);
    if (component && options_.lockstep) {
      // As fast as the component answers: each trigger after the answers to the previous one.
      now = monotonic_ns();
      component->lockstep(*m, [&] { return prefetcher.next(); }, [&](const PrefetchedMessage& out) { send(out); });
    } else if (decision.stepping) {
      now = monotonic_ns();  // a step sends at once
      send(*m);
    } else {
      bool interrupted = false;
      if (!send_on_time(*m, schedule, now, interrupted)) {
        if (interrupted) return PassEnd::kStopped;
        continue;
      }
    }
    if (progress && now >= next_progress) {
      next_progress = now + 1'000'000'000;
      progress(progress_at(log_time_ns));
    }
  }
  return stop_flag().load() ? PassEnd::kStopped : PassEnd::kEnd;
}

}  // namespace hx::recorder
