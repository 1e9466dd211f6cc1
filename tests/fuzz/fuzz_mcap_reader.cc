// Fuzz target: the MCAP reader behind `hx info` and `hx replay`
// (components/recorder/include/hx/recorder/mcap_reader.h). Input: a whole
// file. It is opened twice from memory, on the summary (fast) path and with
// force_scan (the recovery path of a file whose writer was killed), and
// each time used as the tools use it: summary(), the channels' QoS metadata
// (writer_from_channel, as hx replay), readMetadata(), every message visited
// in log-time order (hx replay) and in file order, then validate() (hx info).
// The reader promises never to throw and never to crash: only
// writer_from_channel's std::invalid_argument (documented, handled by hx
// replay) is caught.
#include <memory>
#include <stdexcept>
#include <vector>

#include "fuzz_support.h"
#include "hx/recorder/mcap_reader.h"
#include "hx/recorder/recording.h"

namespace {

using namespace hx::recorder;

volatile std::uint64_t sink = 0;

// Reads every byte of the message (ASan checks the bounds).
std::uint64_t touch(const MessageView& m) {
  HX_FUZZ_CHECK(m.channel != nullptr);
  HX_FUZZ_CHECK(m.size == 0 || m.data != nullptr);
  std::uint64_t sum = m.channel->id + m.log_time_ns + m.sequence;
  for (std::size_t i = 0; i < m.size; ++i) sum = sum * 31 + m.data[i];
  std::uint64_t seq = 0;
  if (read_header_seq(m.data, m.size, seq)) sum += seq;
  if (m.schema) sum += m.schema->data.size() + m.schema->name.size();
  return sum;
}

void exercise(const std::uint8_t* data, std::size_t size, bool force_scan) {
  McapReadOptions options;
  options.force_scan = force_scan;
  McapReader reader(std::make_unique<MemorySource>(std::vector<std::uint8_t>(data, data + size)), options);
  if (force_scan) HX_FUZZ_CHECK(!reader.isIndexed());
  const McapSummary summary = reader.summary();
  for (const ChannelSummary& c : summary.channels) {
    HX_FUZZ_CHECK(c.message_count == 0 || c.first_log_time_ns <= c.last_log_time_ns);
    const Channel* channel = reader.channel(c.channel_id);
    HX_FUZZ_CHECK(channel != nullptr && channel->id == c.channel_id);
    try {
      const WriterDescription w = writer_from_channel(c.topic, channel->metadata);
      sink = sink + w.type.size() + static_cast<std::uint64_t>(w.deadline_ns);
    } catch (const std::invalid_argument&) {
    }
    sink = sink + schema_name_of(c.schema_name).size();
  }
  for (const Metadata& m : reader.readMetadata()) sink = sink + m.name.size() + m.metadata.size();

  std::uint64_t sum = 0;
  const std::uint64_t in_time_order = reader.readMessages(ReadOrder::kLogTime, [&](const MessageView& m) {
    sum += touch(m);
    return true;
  });
  const std::uint64_t in_file_order = reader.readMessages(ReadOrder::kFile, [&](const MessageView& m) {
    sum += touch(m);
    return true;
  });
  // Both orders visit every readable message: the same messages.
  HX_FUZZ_CHECK(in_time_order == in_file_order);
  // A visit that stops at once visits one message at most.
  const std::uint64_t stopped = reader.readMessages(ReadOrder::kLogTime, [](const MessageView&) { return false; });
  HX_FUZZ_CHECK(stopped <= 1 && (stopped == 1) == (in_time_order > 0));
  reader.validate();
  for (const McapDiagnostic& d : reader.diagnostics()) sum += d.toString().size();
  sink = sink + sum;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  exercise(data, size, false);
  exercise(data, size, true);
  return 0;
}
