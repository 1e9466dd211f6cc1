#include "hx/recorder/replay.h"

#include <fnmatch.h>
#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <utility>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace hx::recorder {

namespace {

int64_t now_monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

bool topic_selected(const std::string& topic, const std::vector<std::string>& patterns) {
  if (patterns.empty()) return true;
  for (const std::string& p : patterns)
    if (p == topic || fnmatch(p.c_str(), topic.c_str(), 0) == 0) return true;
  return false;
}

ReplaySchedule::ReplaySchedule(uint64_t first_log_time_ns, int64_t start_monotonic_ns, double rate)
    : first_log_time_ns_(first_log_time_ns), start_ns_(start_monotonic_ns), rate_(rate) {
  if (!(rate > 0.0) || !std::isfinite(rate))
    throw std::invalid_argument("replay rate must be a positive number, got " + std::to_string(rate));
}

int64_t ReplaySchedule::deadline_ns(uint64_t log_time_ns) const {
  // Messages before the first (log-time order makes them rare) are due at once.
  if (log_time_ns <= first_log_time_ns_) return start_ns_;
  const uint64_t offset = log_time_ns - first_log_time_ns_;
  if (rate_ == 1.0) return start_ns_ + static_cast<int64_t>(offset);
  return start_ns_ + static_cast<int64_t>(std::llround(static_cast<double>(offset) / rate_));
}

void ReplaySchedule::rebase(uint64_t log_time_ns, int64_t monotonic_ns, double rate) {
  if (!(rate > 0.0) || !std::isfinite(rate))
    throw std::invalid_argument("replay rate must be a positive number, got " + std::to_string(rate));
  first_log_time_ns_ = log_time_ns;
  start_ns_ = monotonic_ns;
  rate_ = rate;
}

std::optional<ReplayRequest> request_for_key(char key, double position_s, double rate) {
  using K = ReplayRequest::Kind;
  switch (key) {
    case ' ': return ReplayRequest{K::kToggle, 0.0};
    case '.': case 'n': return ReplayRequest{K::kStepMessage, 0.0};
    case 's': return ReplayRequest{K::kStepPeriod, 0.0};
    case '+': case '=': return ReplayRequest{K::kRate, std::min(rate * 2.0, 1000.0)};
    case '-': case '_': return ReplayRequest{K::kRate, std::max(rate / 2.0, 0.001)};
    case ']': return ReplayRequest{K::kSeek, position_s + 1.0};
    case '[': return ReplayRequest{K::kSeek, std::max(0.0, position_s - 1.0)};
    case '}': return ReplayRequest{K::kSeek, position_s + 10.0};
    case '{': return ReplayRequest{K::kSeek, std::max(0.0, position_s - 10.0)};
    case '0': return ReplayRequest{K::kSeek, 0.0};
    case 'q': return ReplayRequest{K::kQuit, 0.0};
    default: return std::nullopt;
  }
}

const char* replay_keys_help() {
  return "keys: space pause/resume, . one message, s one period, + - rate x2 /2, ] [ seek +-1 s, } { +-10 s, "
         "0 the start, q quit";
}

uint64_t ReplayRequests::post(ReplayRequest request) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    request.ticket = ++tickets_;
    queue_.push_back(request);
    pending_.store(true, std::memory_order_release);
  }
  cv_.notify_all();
  return request.ticket;
}

std::vector<ReplayRequest> ReplayRequests::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<ReplayRequest> out;
  out.swap(queue_);
  pending_.store(false, std::memory_order_release);
  return out;
}

bool ReplayRequests::wait_for(int64_t timeout_ns) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_for(lock, std::chrono::nanoseconds(std::max<int64_t>(timeout_ns, 0)), [&] { return !queue_.empty(); });
  return !queue_.empty();
}

int64_t wait_until(int64_t deadline_ns, int64_t spin_ns) {
  const int64_t sleep_until = deadline_ns - spin_ns;
  int64_t now = now_monotonic_ns();
  if (sleep_until > now) {
    timespec ts{};
    ts.tv_sec = sleep_until / 1'000'000'000;
    ts.tv_nsec = sleep_until % 1'000'000'000;
    // Interrupted by a signal (Ctrl-C): return early, the caller checks its stop flag.
    if (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) return now_monotonic_ns();
    now = now_monotonic_ns();
  }
  while (now < deadline_ns) now = now_monotonic_ns();
  return now;
}

int64_t TimingErrors::percentile_abs_ns(double p) const {
  if (errors_ns_.empty()) return 0;
  std::vector<int64_t> sorted(errors_ns_.size());
  std::transform(errors_ns_.begin(), errors_ns_.end(), sorted.begin(), [](int64_t e) { return e < 0 ? -e : e; });
  std::sort(sorted.begin(), sorted.end());
  const double clamped = std::min(1.0, std::max(0.0, p));
  std::size_t rank = static_cast<std::size_t>(std::ceil(clamped * static_cast<double>(sorted.size())));
  if (rank == 0) rank = 1;
  return sorted[rank - 1];
}

std::string TimingErrors::to_json() const {
  char text[256];
  std::snprintf(text, sizeof(text), "{\"count\":%zu,\"p50_us\":%.2f,\"p99_us\":%.2f,\"p999_us\":%.2f,\"max_us\":%.2f}",
                count(), percentile_abs_ns(0.50) * 1e-3, percentile_abs_ns(0.99) * 1e-3,
                percentile_abs_ns(0.999) * 1e-3, max_abs_ns() * 1e-3);
  return text;
}

MessagePrefetcher::MessagePrefetcher(McapReader& reader, Filter keep, std::size_t capacity, std::size_t byte_budget)
    : slots_(std::max<std::size_t>(2, capacity)), byte_budget_(std::max<std::size_t>(1, byte_budget)) {
  thread_ = std::thread([this, &reader, keep = std::move(keep)] { produce(reader, keep); });
}

MessagePrefetcher::~MessagePrefetcher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  not_full_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void MessagePrefetcher::produce(McapReader& reader, const Filter& keep) {
  // Reading ahead is not time-critical: never at the sender's real-time
  // priority (a thread inherits its creator's policy).
  const sched_param normal{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
  std::size_t tail = 0;
  reader.readMessages(ReadOrder::kLogTime, [&](const MessageView& m) {
    if (keep && !keep(m)) return true;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (count_ >= slots_.size() || bytes_ >= byte_budget_) {
        producer_waiting_ = true;
        not_empty_.notify_all();  // wait_until_filled() returns
        not_full_.wait(lock, [&] { return stop_ || !producer_waiting_; });
      }
      if (stop_) return false;
    }
    // The slot at `tail` is free: only this thread touches it until count_ grows.
    PrefetchedMessage& slot = slots_[tail];
    slot.channel_id = m.channel->id;
    slot.sequence = m.sequence;
    slot.log_time_ns = m.log_time_ns;
    slot.publish_time_ns = m.publish_time_ns;
    slot.bytes.assign(m.data, m.data + m.size);
    tail = (tail + 1) % slots_.size();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++count_;
      bytes_ += m.size;
    }
    not_empty_.notify_one();
    return true;
  });
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  not_empty_.notify_all();
}

void MessagePrefetcher::wait_until_filled() {
  std::unique_lock<std::mutex> lock(mutex_);
  not_empty_.wait(lock, [&] { return done_ || producer_waiting_; });
}

const PrefetchedMessage* MessagePrefetcher::next() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (holding_) {  // release the slot handed out last
    bytes_ -= slots_[head_].bytes.size();
    head_ = (head_ + 1) % slots_.size();
    --count_;
    holding_ = false;
    // Wake the reader only at the low watermark: a batch, not a wake-up per message.
    if (producer_waiting_ && count_ <= slots_.size() / 2 && bytes_ <= byte_budget_ / 2) {
      producer_waiting_ = false;
      not_full_.notify_one();
    }
  }
  not_empty_.wait(lock, [&] { return count_ > 0 || done_; });
  if (count_ == 0) return nullptr;
  holding_ = true;
  return &slots_[head_];
}

}  // namespace hx::recorder
