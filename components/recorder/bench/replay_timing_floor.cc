// The machine's floor for replay timing: the same wait as `hx replay`
// (recorder::wait_until: clock_nanosleep to `spin` before the deadline, then
// a busy-wait, with the timer slack at 1 ns) on a 1 kHz schedule, with no
// file and no DDS. bench/replay_timing.sh runs it beside `hx replay` so that
// the replay's error can be read against what the scheduler allows at that
// moment (on a shared virtual machine the busy-wait itself is sometimes
// descheduled for milliseconds).
//   replay_timing_floor [--seconds S] [--spin-us U] [--priority P]
// Prints {"count":..,"p50_us":..,"p99_us":..,"p999_us":..,"max_us":..}.
#include <sched.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "hx/core/clock.h"
#include "hx/core/loop.h"
#include "hx/recorder/replay.h"

namespace {

struct Options {
  double seconds = 6.0;
  double spin_us = 300.0;
  int priority = 0;
};

/// 0: parsed; otherwise the exit code (2: bad arguments, said on stderr).
int parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--seconds" && has_value) {
      o.seconds = std::atof(argv[++i]);
    } else if (arg == "--spin-us" && has_value) {
      o.spin_us = std::atof(argv[++i]);
    } else if (arg == "--priority" && has_value) {
      o.priority = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: replay_timing_floor [--seconds S (6)] [--spin-us U (300)] [--priority P (0: normal)]\n"
                   "unknown or incomplete argument: %s\n",
                   arg.c_str());
      return 2;
    }
  }
  if (!(o.seconds > 0.0) || !(o.spin_us >= 0.0)) {
    std::fprintf(stderr, "replay_timing_floor: --seconds must be > 0 and --spin-us >= 0\n");
    return 2;
  }
  return 0;
}

/// The 1 kHz schedule's wake-up errors, as hx replay waits.
hx::recorder::TimingErrors measure(const Options& o) {
  constexpr int64_t kPeriodNs = 1'000'000;
  const auto count = static_cast<std::size_t>(o.seconds * 1000.0);
  hx::recorder::TimingErrors errors;
  errors.reserve(count);
  const int64_t start = hx::monotonic_ns() + kPeriodNs;
  const auto spin_ns = static_cast<int64_t>(o.spin_us * 1e3);
  for (std::size_t k = 0; k < count; ++k) {
    const int64_t due = start + static_cast<int64_t>(k) * kPeriodNs;
    errors.add(hx::recorder::wait_until(due, spin_ns) - due);
  }
  return errors;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (const int code = parse(argc, argv, options); code != 0) return code;
  if (options.priority > 0) {
    sched_param param{};
    param.sched_priority = options.priority;
    if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
      std::fprintf(stderr, "replay_timing_floor: SCHED_FIFO %d refused: %s\n", options.priority, std::strerror(errno));
      return 1;
    }
  }
  hx::use_precise_timers();
  std::printf("%s\n", measure(options).to_json().c_str());
  return 0;
}
