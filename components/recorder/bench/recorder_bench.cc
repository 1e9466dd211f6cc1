// The recorder's per-message path: RecordingSession::record (header.seq read,
// per-writer gap statistics, MCAP message into a zstd chunk) into a counting
// sink, with the flush timer checked per message as the node does per wake-up.
//   BM_RecorderPath/100B   100-byte samples (hx header + doubles)
//   BM_RecorderPath/10kB   10 kB samples
// items_per_second = messages/s, bytes_per_second = payload bytes/s.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "hx/recorder/recording.h"

namespace {

using hx::recorder::RecordingSession;

class CountingSink final : public hx::recorder::ByteSink {
 public:
  void write(const std::uint8_t*, std::size_t size) override { bytes_ += size; }
  void flush() override {}

 private:
  std::uint64_t bytes_ = 0;
};

// CDR samples as an hx writer sends them: encapsulation, header.seq, then
// slowly varying doubles; a pool larger than two chunks so that no chunk repeats.
std::vector<std::vector<std::uint8_t>>& pool(std::size_t size) {
  static std::vector<std::vector<std::uint8_t>> small, large;
  auto& p = size <= 100 ? small : large;
  if (p.empty()) {
    const std::size_t count = std::max<std::size_t>(16, (2u << 20) / size + 1);
    std::mt19937 random(1);
    std::normal_distribution<double> noise(0.0, 1e-3);
    for (std::size_t i = 0; i < count; ++i) {
      std::vector<std::uint8_t> bytes(size, 0);
      bytes[1] = 0x01;
      for (std::size_t o = 12; o + 8 <= size; o += 8) {
        const double v = 0.5 + noise(random);
        std::memcpy(bytes.data() + o, &v, 8);
      }
      p.push_back(std::move(bytes));
    }
  }
  return p;
}

void BM_RecorderPath(benchmark::State& state, std::size_t size) {
  auto& payloads = pool(size);
  hx::recorder::RecordingOptions options;  // zstd level 1, 1 MiB chunks, 1 s flush
  RecordingSession session(
      std::make_unique<hx::recorder::McapWriter>(std::make_unique<CountingSink>(), options.mcap), options);
  hx::recorder::WriterDescription w;
  w.topic = "hx/cable/a/state";
  w.type = "hx::Signal";
  w.guid = "0102030405060708090a0b0c|00000103";
  const auto id = session.add_writer(w);
  int64_t t = 1'700'000'000'000'000'000;
  uint64_t seq = 0;
  for (auto _ : state) {
    auto& bytes = payloads[seq % payloads.size()];
    ++seq;
    std::memcpy(bytes.data() + 4, &seq, 8);  // header.seq, little endian
    t += 1000;
    session.record(id, bytes.data(), bytes.size(), t, t - 500);
    session.flush_if_due(t);
  }
  session.close();
  if (session.writers()[id].seq.gaps != 0) state.SkipWithError("seq gaps in a gap-free stream");
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(size));
}
BENCHMARK_CAPTURE(BM_RecorderPath, 100B, 100);
BENCHMARK_CAPTURE(BM_RecorderPath, 10kB, 10000);

}  // namespace

BENCHMARK_MAIN();
