// The DDS endpoints of hx replay: see replay_endpoints.h.
#include "hx/recorder/replay_endpoints.h"

#include <set>
#include <thread>

#include "hx/core/clock.h"
#include "hx/core/stop.h"
#include "hx/recorder/recorded_qos.h"

namespace hx::recorder {

ReplayWriters::ReplayWriters(Participant& participant, const ReplayPlan& plan) : writers_(plan.writers.size()) {
  std::set<std::string> topics;
  for (std::size_t id = 0; id < plan.writers.size(); ++id) {
    if (!plan.replays(static_cast<uint16_t>(id))) continue;
    const WriterDescription& w = plan.writers[id];
    writers_[id].topic = w.topic;
    writers_[id].writer = std::make_unique<RawWriter>(participant, w.topic, w.type, offered_qos(w));
    topics.insert(w.topic);
  }
  topic_count_ = topics.size();
  sample_.bytes.reserve(64 * 1024);
}

std::vector<std::string> ReplayWriters::wait_for_readers(int readers, double timeout_s) {
  auto short_of_readers = [&] {
    std::vector<std::string> out;
    for (const ChannelWriter& w : writers_)
      if (w.writer && w.writer->matched_readers() < readers) out.push_back(w.topic);
    return out;
  };
  if (readers <= 0) return {};
  const int64_t end = monotonic_ns() + static_cast<int64_t>(timeout_s * 1e9);
  while (!short_of_readers().empty() && monotonic_ns() < end && !stop_flag().load())
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  return short_of_readers();
}

bool ReplayWriters::send(const PrefetchedMessage& message) {
  sample_.bytes.assign(message.bytes.begin(), message.bytes.end());
  return writers_[message.channel_id].writer->write(sample_);
}

void ReplayWriters::wait_for_acknowledgments() {
  for (ChannelWriter& w : writers_)
    if (w.writer) w.writer->dds().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
}

ComponentReaders::ComponentReaders(Participant& participant, ComparisonSetup& setup) : setup_(setup) {
  for (std::size_t i = 0; i < setup.comparisons.size(); ++i)
    readers_.push_back(std::make_unique<RawReader>(participant, setup.comparisons[i]->topic(),
                                                   setup.types_by_comparison[i], false, false, &wakeup_));
}

void ComponentReaders::drain() {
  eprosima::fastdds::dds::SampleInfo info;
  for (std::size_t i = 0; i < readers_.size(); ++i)
    while (readers_[i]->take_next(sample_, info))
      if (info.valid_data) setup_.comparisons[i]->add_replayed(sample_.bytes.data(), sample_.bytes.size());
}

}  // namespace hx::recorder
