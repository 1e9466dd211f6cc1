// Write throughput of McapWriter (zstd level 1, 1 MiB chunks) into memory.
//   BM_McapWrite/100B   100-byte messages
//   BM_McapWrite/10kB   10 kB messages
// items_per_second = messages/s, bytes_per_second = payload bytes/s.
#include <benchmark/benchmark.h>

#include <cstring>
#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

#include "hx/recorder/mcap_reader.h"
#include "hx/recorder/mcap_writer.h"

namespace {

using hx::recorder::Compression;
using hx::recorder::McapWriter;
using hx::recorder::McapWriterOptions;
using hx::recorder::MemorySink;

// A sink that only counts (measures the writer, not memory growth).
class CountingSink final : public hx::recorder::ByteSink {
 public:
  void write(const std::uint8_t*, std::size_t size) override { bytes_ += size; }
  void flush() override {}
  std::uint64_t bytes() const { return bytes_; }

 private:
  std::uint64_t bytes_ = 0;
};

// Sensor-like payloads: slowly varying doubles (what the 1 kHz topics carry).
std::vector<std::uint8_t> makePayload(std::size_t size, std::uint32_t seed) {
  std::vector<std::uint8_t> payload(size);
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, 1e-3);
  for (std::size_t i = 0; i + 8 <= size; i += 8) {
    const double value = 0.5 + noise(random);
    std::memcpy(payload.data() + i, &value, 8);
  }
  return payload;
}

// A pool of distinct payloads larger than two chunks, so that no chunk sees a repeat.
const std::vector<std::vector<std::uint8_t>>& payloadPool(std::size_t message_bytes) {
  static std::vector<std::vector<std::uint8_t>> pool_100, pool_10k;
  auto& pool = message_bytes <= 100 ? pool_100 : pool_10k;
  if (pool.empty()) {
    const std::size_t count = std::max<std::size_t>(16, (2u << 20) / message_bytes + 1);
    for (std::size_t i = 0; i < count; ++i) {
      pool.push_back(makePayload(message_bytes, static_cast<std::uint32_t>(i)));
    }
  }
  return pool;
}

void writeMessages(benchmark::State& state, std::size_t message_bytes, Compression compression,
                   bool to_file = false) {
  const auto& payloads = payloadPool(message_bytes);
  McapWriterOptions options;
  options.compression = compression;
  options.compression_level = 1;
  std::unique_ptr<hx::recorder::ByteSink> sink = std::make_unique<CountingSink>();
  const std::string path = "/tmp/hx_mcap_bench_" + std::to_string(::getpid()) + ".mcap";
  if (to_file) sink = std::make_unique<hx::recorder::FileSink>(path);
  McapWriter writer(std::move(sink), options);
  const std::uint16_t schema = writer.addSchema("hx::Sample", "omgidl", std::string("module hx {};"));
  const std::uint16_t channel = writer.addChannel("hx/cable/a/state", "cdr", schema);
  std::uint64_t time_ns = 1'000'000'000;
  std::uint32_t sequence = 0;
  for (auto _ : state) {
    const auto& payload = payloads[sequence % payloads.size()];
    writer.writeMessage(channel, sequence++, time_ns, time_ns, payload.data(), payload.size());
    time_ns += 1'000'000;
  }
  writer.close();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * message_bytes));
  const double written = static_cast<double>(writer.statistics().bytes_written);
  state.counters["ratio"] = static_cast<double>(state.iterations() * message_bytes) / written;
  if (to_file) std::remove(path.c_str());
}

void BM_McapWrite100B(benchmark::State& state) { writeMessages(state, 100, Compression::kZstd); }
void BM_McapWrite10kB(benchmark::State& state) { writeMessages(state, 10'000, Compression::kZstd); }
void BM_McapWriteFile100B(benchmark::State& state) {
  writeMessages(state, 100, Compression::kZstd, true);
}
void BM_McapWriteLz4100B(benchmark::State& state) { writeMessages(state, 100, Compression::kLz4); }
void BM_McapWriteLz410kB(benchmark::State& state) { writeMessages(state, 10'000, Compression::kLz4); }

// Read back (scan of a 20k-message in-memory file, zstd).
void BM_McapReadAll100B(benchmark::State& state) {
  static const std::vector<std::uint8_t> file = [] {
    McapWriter writer(std::make_unique<MemorySink>());
    const std::uint16_t channel = writer.addChannel("t", "cdr", 0);
    const auto payload = makePayload(100, 1);
    for (std::uint32_t i = 0; i < 20000; ++i) {
      writer.writeMessage(channel, i, i, i, payload.data(), payload.size());
    }
    writer.close();
    return static_cast<const MemorySink&>(writer.sink()).bytes();
  }();
  std::uint64_t messages = 0;
  for (auto _ : state) {
    hx::recorder::McapReader reader(std::make_unique<hx::recorder::MemorySource>(file));
    messages += reader.readMessages(hx::recorder::ReadOrder::kLogTime,
                                    [](const hx::recorder::MessageView&) { return true; });
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(messages));
}

}  // namespace

BENCHMARK(BM_McapWrite100B)->Name("BM_McapWrite/100B");
BENCHMARK(BM_McapWrite10kB)->Name("BM_McapWrite/10kB");
BENCHMARK(BM_McapWriteFile100B)->Name("BM_McapWriteFile/100B");
BENCHMARK(BM_McapWriteLz4100B)->Name("BM_McapWriteLz4/100B");
BENCHMARK(BM_McapWriteLz410kB)->Name("BM_McapWriteLz4/10kB");
BENCHMARK(BM_McapReadAll100B)->Name("BM_McapRead/100B");

BENCHMARK_MAIN();
