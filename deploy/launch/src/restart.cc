#include "hx/launch/restart.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace hx::launch {

RestartDecision RestartTracker::on_end(const ProcessEnd& end, double now_s) {
  RestartDecision d;
  const bool failed = end.signaled || end.code != 0;
  if (policy_.mode == RestartMode::never) {
    d.reason = "restart: never";
    return d;
  }
  if (policy_.mode == RestartMode::on_failure && !failed) {
    d.reason = "it finished (exit status 0; restart: on-failure)";
    return d;
  }
  if (!end.signaled && end.code == kConfigErrorExit) {
    d.reason = "a configuration error (exit status 2) does not heal by restarting";
    return d;
  }
  while (!recent_.empty() && now_s - recent_.front() > policy_.window_s) recent_.pop_front();
  if (static_cast<int>(recent_.size()) >= policy_.max_restarts) {
    d.gave_up = true;
    d.reason = "restarted " + std::to_string(recent_.size()) + " times within " +
               std::to_string(static_cast<int>(std::lround(policy_.window_s))) + " s (max_restarts " +
               std::to_string(policy_.max_restarts) + "): giving up";
    return d;
  }
  d.restart = true;
  d.delay_s = std::min(policy_.backoff_max_s, policy_.backoff_initial_s * std::pow(2.0, static_cast<double>(recent_.size())));
  recent_.push_back(now_s);
  ++restarts_;
  d.reason = "restart " + std::to_string(restarts_);
  return d;
}

RestartMode parse_restart_mode(const std::string& text) {
  if (text == "never") return RestartMode::never;
  if (text == "on-failure") return RestartMode::on_failure;
  if (text == "always") return RestartMode::always;
  throw std::invalid_argument("expected never, on-failure or always, not '" + text + "'");
}

const char* to_string(RestartMode mode) {
  switch (mode) {
    case RestartMode::never: return "never";
    case RestartMode::on_failure: return "on-failure";
    case RestartMode::always: return "always";
  }
  return "?";
}

std::string describe(const ProcessEnd& end) {
  if (end.signaled) return "killed by signal " + std::to_string(end.code) + " (" + strsignal(end.code) + ")";
  if (end.code == kDriverFaultExit) return "exit status " + std::to_string(end.code) + " (a driver fault)";
  return "exit status " + std::to_string(end.code);
}

}  // namespace hx::launch
