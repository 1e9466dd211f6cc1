#include "hx/core/component.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "hx/core/security.h"

namespace hx {

/// The timer thread of a component: sleeps until the earliest armed timer
/// or watchdog deadline (absolute, CLOCK_MONOTONIC, 1 ns slack) and runs
/// what is due under its strand.
class ComponentTimers {
 public:
  ComponentTimers() : thread_([this] { run(); }) {}
  ~ComponentTimers() { stop(); }

  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_one();
    if (thread_.joinable()) thread_.join();
  }
  Timer& add(std::unique_ptr<Timer> timer) {
    std::lock_guard<std::mutex> lock(mutex_);
    timers_.push_back(std::move(timer));
    return *timers_.back();
  }
  Watchdog& add(std::unique_ptr<Watchdog> watchdog) {
    std::lock_guard<std::mutex> lock(mutex_);
    watchdogs_.push_back(std::move(watchdog));
    return *watchdogs_.back();
  }
  /// A deadline earlier than the thread's wake-up: wake it to sleep again.
  void deadline_changed(int64_t deadline_ns) {
    // Asleep until a later time, or computing (0): tell it. Asleep until an
    // earlier time: it will see this deadline when it wakes.
    const int64_t sleeping_until = sleeping_until_ns_.load(std::memory_order_acquire);
    if (sleeping_until != 0 && deadline_ns >= sleeping_until) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      changed_ = true;
    }
    wake_.notify_one();
  }

 private:
  void run() {
    use_precise_timers();
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      int64_t next = Timer::kNever;
      for (const auto& t : timers_) next = std::min(next, t->deadline_ns_.load(std::memory_order_acquire));
      for (const auto& w : watchdogs_) {
        const int64_t fed = w->last_feed_ns_.load(std::memory_order_acquire);
        if (fed != 0 && !w->expired_.load(std::memory_order_acquire)) next = std::min(next, fed + w->timeout_ns_);
      }
      const int64_t now = monotonic_ns();
      if (next > now) {
        // Wake at the deadline or when one moves earlier (at most every 100 ms, to see new ports).
        const int64_t until = std::min(next, now + 100'000'000);
        sleeping_until_ns_.store(until, std::memory_order_release);
        changed_ = false;
        wake_.wait_until(lock, std::chrono::steady_clock::time_point(std::chrono::nanoseconds(until)),
                         [&] { return stopping_ || changed_; });
        sleeping_until_ns_.store(0, std::memory_order_release);
        continue;
      }
      // Run what is due, each under its strand (without this thread's lock:
      // a handler may arm a timer meanwhile).
      std::vector<Timer*> due_timers;
      std::vector<Watchdog*> due_watchdogs;
      for (const auto& t : timers_)
        if (t->deadline_ns_.load(std::memory_order_acquire) <= now) due_timers.push_back(t.get());
      for (const auto& w : watchdogs_) {
        const int64_t fed = w->last_feed_ns_.load(std::memory_order_acquire);
        if (fed != 0 && !w->expired_.load(std::memory_order_acquire) && fed + w->timeout_ns_ <= now)
          due_watchdogs.push_back(w.get());
      }
      lock.unlock();
      for (Timer* t : due_timers) {
        std::lock_guard<std::mutex> strand(t->strand_.mutex());
        if (!t->owner_.open_.load(std::memory_order_acquire)) continue;
        const int64_t deadline = t->deadline_ns_.load(std::memory_order_acquire);
        if (deadline > monotonic_ns()) continue;  // re-armed meanwhile
        t->deadline_ns_.store(Timer::kNever, std::memory_order_release);
        t->on_expiry_(monotonic_ns());
      }
      for (Watchdog* w : due_watchdogs) {
        std::lock_guard<std::mutex> strand(w->strand_.mutex());
        if (!w->owner_.open_.load(std::memory_order_acquire)) continue;
        const int64_t t_now = monotonic_ns();
        if (t_now - w->last_feed_ns_.load(std::memory_order_acquire) < w->timeout_ns_) continue;  // fed meanwhile
        w->expired_.store(true, std::memory_order_release);
        w->timeouts_.increment();
        w->on_timeout_(t_now);
      }
      lock.lock();
    }
  }

  std::mutex mutex_;  // guards the lists and the flags below (never held while a callback runs)
  std::condition_variable wake_;
  std::deque<std::unique_ptr<Timer>> timers_;
  std::deque<std::unique_ptr<Watchdog>> watchdogs_;
  bool stopping_ = false;
  bool changed_ = false;
  std::atomic<int64_t> sleeping_until_ns_{0};
  std::thread thread_;  // last: starts once the rest exists
};

void Timer::arm(int64_t deadline_ns) {
  deadline_ns_.store(deadline_ns, std::memory_order_release);
  owner_.timers_->deadline_changed(deadline_ns);
}

void Timer::cancel() { deadline_ns_.store(kNever, std::memory_order_release); }

void Watchdog::feed(int64_t now_ns) {
  last_feed_ns_.store(now_ns, std::memory_order_release);
  // After an expiry (or the first feed) the timer thread is not watching this one.
  if (expired_.exchange(false, std::memory_order_acq_rel) || !armed_) {
    armed_ = true;
    owner_.timers_->deadline_changed(now_ns + timeout_ns_);
  }
}

Component::Component(NodeRuntime& node) : node_(node) {
  ports_.push_back({std::string(topics::kStatus.name), true});  // NodeRuntime publishes it
  // The inputs' deadlines (hx/core/deadline_watch.h): a silent writer's
  // misses are counted, and named once it is silent for 250 ms.
  deadline_check_ = node_.add_periodic_check([this](int64_t now_ns) {
    std::lock_guard<std::mutex> lock(inputs_mutex_);
    for (auto& input : inputs_) input->check_deadline(now_ns);
  });
}

Component::~Component() { shutdown(); }

void Component::shutdown() {
  open_.store(false, std::memory_order_release);
  if (deadline_check_ != 0) node_.remove_periodic_check(deadline_check_);
  deadline_check_ = 0;
  for (auto& input : inputs_) input->close();
  if (timers_) timers_->stop();
}

Strand& Component::add_strand() { return strands_.emplace_back(); }

WriterWatch Component::writer_watch() {
  if (!second_writer_samples_) second_writer_samples_ = &node_.counter("second_writer_samples");
  return {[this](const std::string& message) { node_.report_error(message); }, second_writer_samples_};
}

Timer& Component::timer(std::function<void(int64_t)> on_expiry, Strand* strand) {
  if (!timers_) timers_ = std::make_unique<ComponentTimers>();
  return timers_->add(std::unique_ptr<Timer>(new Timer(*this, strand ? *strand : strand_, std::move(on_expiry))));
}

Watchdog& Component::watchdog(const std::string& name, int64_t timeout_ns, std::function<void(int64_t)> on_timeout,
                              Strand* strand) {
  if (!timers_) timers_ = std::make_unique<ComponentTimers>();
  Counter& timeouts = node_.counter(name + "_timeouts");
  return timers_->add(std::unique_ptr<Watchdog>(
      new Watchdog(*this, strand ? *strand : strand_, timeout_ns, std::move(on_timeout), timeouts)));
}

std::vector<std::string> ungranted_ports(const std::string& role, const std::vector<DeclaredPort>& ports) {
  const security::Role* grants = security::find_role(role);
  if (!grants) throw std::invalid_argument("no security role '" + role + "' (components/core/src/topics.cc)");
  std::vector<std::string> out;
  for (const DeclaredPort& p : ports) {
    const bool granted = p.writes ? security::may_publish(*grants, p.topic) : security::may_subscribe(*grants, p.topic);
    if (!granted) out.push_back((p.writes ? "writes " : "reads ") + p.topic);
  }
  return out;
}

void check_ports_granted(const std::string& role, const std::vector<DeclaredPort>& ports) {
  const std::vector<std::string> ungranted = ungranted_ports(role, ports);
  if (ungranted.empty()) return;
  std::string list;
  for (const std::string& p : ungranted) list += (list.empty() ? "" : ", ") + p;
  throw std::logic_error("the component " + list + ", which its security role '" + role +
                         "' does not grant: declare the port and the grant together (components/core/src/topics.cc)");
}

void print_ports(const std::string& role, const std::vector<DeclaredPort>& ports) {
  std::printf("role %s\n", role.c_str());
  for (const DeclaredPort& p : ports) std::printf("%s %s\n", p.writes ? "writes" : "reads", p.topic.c_str());
  std::fflush(stdout);
}

}  // namespace hx
