#pragma once
// The DDS endpoints of `hx replay`: one raw writer per recorded writer, under
// its type name and offered QoS (ReplayWriters, the player's ReplaySink), and
// one raw reader per compared output of a component under test
// (ComponentReaders, the lockstep driver's ComponentOutputs).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hx/core/raw.h"
#include "hx/recorder/lockstep.h"
#include "hx/recorder/player.h"
#include "hx/recorder/replay_controls.h"

namespace hx::recorder {

class ReplayWriters final : public ReplaySink {
 public:
  /// A writer per channel the plan replays (offered_qos(), hx/recorder/recorded_qos.h).
  /// Throws DdsError when one is refused (in a secure lab: the permissions).
  ReplayWriters(Participant& participant, const ReplayPlan& plan);
  /// Waits until every writer has matched `readers` readers or `timeout_s`
  /// passed, then 300 ms more for the readers' side of the match (a
  /// best-effort reader drops samples of a writer it has not matched yet).
  /// Returns the topics still short of readers.
  std::vector<std::string> wait_for_readers(int readers, double timeout_s);
  /// The position goes to `controls` (hx/replay/state) from now on.
  void report_positions_to(ControlChannel* controls) { controls_ = controls; }
  bool send(const PrefetchedMessage& message) override;
  void position(uint64_t log_time_ns, uint64_t sent, uint32_t pass) override {
    if (controls_) controls_->update(log_time_ns, sent, pass);
  }
  /// Reliable readers get the last samples before the writers go (up to 1 s each).
  void wait_for_acknowledgments();
  /// How many topics are replayed.
  std::size_t topic_count() const { return topic_count_; }

 private:
  struct ChannelWriter {
    std::string topic;
    std::unique_ptr<RawWriter> writer;
  };
  std::vector<ChannelWriter> writers_;  // by channel id
  std::size_t topic_count_ = 0;
  RawSample sample_;
  ControlChannel* controls_ = nullptr;
};

class ComponentReaders final : public ComponentOutputs {
 public:
  /// A best-effort keep-all reader per comparison (it matches every writer;
  /// nothing is lost between drains). `setup` must outlive it.
  ComponentReaders(Participant& participant, ComparisonSetup& setup);
  void drain() override;
  void wait(int64_t timeout_ns) override { wakeup_.wait_for(std::chrono::nanoseconds(timeout_ns)); }

 private:
  ComparisonSetup& setup_;
  Wakeup wakeup_;
  std::vector<std::unique_ptr<RawReader>> readers_;  // by comparison
  RawSample sample_;
};

}  // namespace hx::recorder
