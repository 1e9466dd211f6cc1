// The figures a node publishes in ComponentStatus.values (hx status shows
// them): counters of events and gauges of quantities, each a single
// lock-free atomic, so that a 1 kHz handler updates one with a relaxed store
// while the status thread reads it.
//
//   hx::Counter& accepted = node.counter("commands_accepted");   // at start-up
//   hx::Gauge& position = node.gauge("object_x_m");
//   accepted.increment();                                         // in a handler
//   position.set(x);
//
// A counter counts events since the process started (commands accepted,
// timeouts); set() copies a count kept elsewhere (a library's counters
// struct). A gauge holds the latest value of a quantity (a rate, a position,
// a size). Both are published as doubles, exact up to 2^53 events.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <vector>

namespace hx {

class Counter {
 public:
  /// One more event (or `events` more).
  void increment(uint64_t events = 1) { value_.fetch_add(events, std::memory_order_relaxed); }
  /// The count, when it is kept elsewhere.
  void set(uint64_t value) { value_.store(value, std::memory_order_relaxed); }
  uint64_t value() const { return value_.load(std::memory_order_relaxed); }

 private:
  std::atomic<uint64_t> value_{0};
  static_assert(std::atomic<uint64_t>::is_always_lock_free, "a counter must be lock-free");
};

class NodeRuntime;

class Gauge {
 public:
  void set(double value) { value_.store(value, std::memory_order_relaxed); }
  double value() const { return value_.load(std::memory_order_relaxed); }

 private:
  std::atomic<double> value_{0.0};
  static_assert(std::atomic<double>::is_always_lock_free, "a gauge must be lock-free");
};

/// The named counters and gauges of one node, in the order they were made
/// (ComponentStatus carries at most 32 values: the first ones, and the node
/// logs an error naming the first it leaves out). Making one
/// is not thread-safe (the owner serialises it); reading and updating are.
class MetricSet {
 public:
  Counter& counter(const std::string& name);
  Gauge& gauge(const std::string& name);
  /// Calls `visit(name, value)` for each, in the order they were made.
  void for_each(const std::function<void(const std::string&, double)>& visit) const;
  std::size_t size() const { return order_.size(); }

 private:
  struct Entry {
    std::string name;
    const Counter* counter = nullptr;  // one of the two
    const Gauge* gauge = nullptr;
  };
  std::deque<Counter> counters_;  // deques: a reference stays valid as more are made
  std::deque<Gauge> gauges_;
  std::vector<Entry> order_;
};

}  // namespace hx
