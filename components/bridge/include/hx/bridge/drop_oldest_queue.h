// The bounded per-client send queue of hx bridge (docs/bridge.md, "Slow
// clients"): when it is full, a new message replaces the oldest one, which
// is counted as dropped. Pushing never waits and, once every slot has held a
// message as large as the next, never allocates: slots are swapped in and
// out, so their buffers circulate between the queue and its users.
//
//   DropOldestQueue<std::string> queue(256);
//   std::string& slot = queue.push_slot();   // overwrite with the new message
//   std::string out; while (queue.pop(out)) send(out);
//
// Not thread-safe: the bridge guards each client's queue with its own mutex.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

namespace hx::bridge {

template <class T>
class DropOldestQueue {
 public:
  explicit DropOldestQueue(std::size_t capacity) : slots_(capacity) {
    if (capacity == 0) throw std::invalid_argument("DropOldestQueue: capacity must be at least 1");
  }

  /// The slot for a new message at the back; when the queue is full, the
  /// oldest message's slot (it is dropped and counted). The caller overwrites it.
  T& push_slot() {
    if (size_ == slots_.size()) {
      head_ = (head_ + 1) % slots_.size();
      --size_;
      ++dropped_;
    }
    T& slot = slots_[(head_ + size_) % slots_.size()];
    ++size_;
    ++pushed_;
    return slot;
  }

  /// Moves the oldest message into `out` (swapping buffers); false when empty.
  bool pop(T& out) {
    if (size_ == 0) return false;
    std::swap(out, slots_[head_]);
    head_ = (head_ + 1) % slots_.size();
    --size_;
    return true;
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::size_t capacity() const { return slots_.size(); }
  /// Messages replaced before they were popped (or cleared), since construction.
  uint64_t dropped() const { return dropped_; }
  uint64_t pushed() const { return pushed_; }

 private:
  std::vector<T> slots_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  uint64_t dropped_ = 0;
  uint64_t pushed_ = 0;
};

}  // namespace hx::bridge
