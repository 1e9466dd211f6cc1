// Compatibility of McapWriter with the official TypeScript MCAP and OMG IDL readers:
// writes files (zstd, lz4, none) holding an omgidl schema and hand-serialized CDR
// (XCDR1, little endian, as Fast CDR 1.0 writes it), then runs
// tests/mcap_compat/check.mjs on each and requires that it decodes exactly the
// values written.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "hx/recorder/mcap_writer.h"

namespace hx::recorder {
namespace {

const char* kSampleIdl = R"(module hx {
  struct Header {
    unsigned long long seq;
    long long stamp_ns;
    string<32> source;
  };
  @final struct Sample {
    Header header;
    double values[8];
  };
};
)";

// Plain CDR (XCDR1) little endian: encapsulation 00 01 00 00, then fields aligned to
// their size relative to the end of the encapsulation header.
class CdrWriter {
 public:
  CdrWriter() : bytes_{0x00, 0x01, 0x00, 0x00} {}
  void align(std::size_t size) {
    while ((bytes_.size() - 4) % size != 0) bytes_.push_back(0);
  }
  template <typename T>
  void put(T value) {
    align(sizeof(T));
    std::uint8_t raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));  // little-endian host (x86-64, aarch64)
    bytes_.insert(bytes_.end(), raw, raw + sizeof(T));
  }
  void putString(const std::string& text) {
    put<std::uint32_t>(static_cast<std::uint32_t>(text.size() + 1));  // includes the NUL
    bytes_.insert(bytes_.end(), text.begin(), text.end());
    bytes_.push_back(0);
  }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

struct Sample {
  std::uint64_t seq;
  std::int64_t stamp_ns;
  std::string source;
  double values[8];
};

Sample makeSample(int i) {
  Sample sample{};
  sample.seq = 10'000'000'000ull + static_cast<std::uint64_t>(i);  // beyond 2^32
  sample.stamp_ns = -5'000'000'000ll + 1'000'000ll * i;
  sample.source = std::string("cable_gw_") + std::string(static_cast<std::size_t>(i % 7), 'x');
  for (int k = 0; k < 8; ++k) sample.values[k] = 0.25 * i - 1.5 * k;
  return sample;
}

std::vector<std::uint8_t> serialize(const Sample& sample) {
  CdrWriter cdr;
  cdr.put<std::uint64_t>(sample.seq);
  cdr.put<std::int64_t>(sample.stamp_ns);
  cdr.putString(sample.source);
  for (const double value : sample.values) cdr.put<double>(value);
  return cdr.bytes();
}

std::string toJson(const Sample& sample) {
  std::string json = "{\"header\":{\"seq\":\"" + std::to_string(sample.seq) +
                     "\",\"stamp_ns\":\"" + std::to_string(sample.stamp_ns) +
                     "\",\"source\":\"" + sample.source + "\"},\"values\":[";
  for (int k = 0; k < 8; ++k) {
    char number[32];
    std::snprintf(number, sizeof(number), "%.17g", sample.values[k]);
    json += (k ? "," : "") + std::string(number);
  }
  return json + "]}";
}

std::string shellQuote(const std::string& text) { return "'" + text + "'"; }

TEST(McapCompat, TypeScriptReadersDecodeEveryMessage) {
  const char* node = std::getenv("HX_NODE");
  const char* compat_dir = std::getenv("HX_MCAP_COMPAT_DIR");
  ASSERT_TRUE(node && *node && std::string(node).find("NOTFOUND") == std::string::npos)
      << "node not found by CMake (find_program(NODE node)); run deploy/install-deps";
  ASSERT_NE(compat_dir, nullptr) << "HX_MCAP_COMPAT_DIR not set (run through ctest)";
  struct stat info {};
  ASSERT_EQ(::stat((std::string(compat_dir) + "/node_modules/@mcap/core").c_str(), &info), 0)
      << compat_dir << "/node_modules is missing: run deploy/install-deps --tests "
      << "(it runs npm install in tests/mcap_compat)";

  const std::string out_dir = ::testing::TempDir();
  const int kMessages = 250;
  for (const Compression compression :
       {Compression::kZstd, Compression::kLz4, Compression::kNone}) {
    const std::string name = compression == Compression::kNone
                                 ? std::string("none")
                                 : std::string(compressionName(compression));
    const std::string path = out_dir + "/hx_mcap_compat_" + name + ".mcap";
    const std::string expect_path = out_dir + "/hx_mcap_compat_" + name + ".json";
    {
      McapWriterOptions options;
      options.compression = compression;
      options.chunk_size_bytes = 8 * 1024;  // several chunks
      auto writer = McapWriter::openFile(path, options);
      const std::uint16_t schema = writer->addSchema("hx::Sample", "omgidl", std::string(kSampleIdl));
      const std::uint16_t samples = writer->addChannel(
          "hx/test/sample", "cdr", schema,
          {{"reliability", "best_effort"}, {"durability", "volatile"}, {"history_depth", "1"}});
      const std::uint16_t raw = writer->addChannel("hx/test/raw", "x-raw", 0);
      std::ofstream expect(expect_path);
      expect << "{\"hx/test/sample\":[";
      for (int i = 0; i < kMessages; ++i) {
        const Sample sample = makeSample(i);
        const std::vector<std::uint8_t> cdr = serialize(sample);
        const std::uint64_t time_ns = 1'700'000'000'000'000'000ull + 1'000'000ull * i;
        writer->writeMessage(samples, static_cast<std::uint32_t>(i), time_ns, time_ns - 5,
                             cdr.data(), cdr.size());
        if (i % 10 == 0) {
          const std::uint8_t bytes[3] = {1, 2, 3};
          writer->writeMessage(raw, static_cast<std::uint32_t>(i / 10), time_ns + 1, time_ns + 1,
                               bytes, sizeof(bytes));
        }
        expect << (i ? "," : "") << toJson(sample);
      }
      expect << "]}\n";
      writer->addMetadata("deployment", {{"host", "test"}});
      writer->close();
    }
    const std::string command = shellQuote(node) + " " +
                                shellQuote(std::string(compat_dir) + "/check.mjs") + " " +
                                shellQuote(path) + " --expect " + shellQuote(expect_path) +
                                " 2>&1";
    std::FILE* pipe = ::popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr) << command;
    std::string output;
    char buffer[4096];
    while (std::fgets(buffer, sizeof(buffer), pipe)) output += buffer;
    const int status = ::pclose(pipe);
    EXPECT_EQ(status, 0) << name << ": " << command << "\n" << output;
    EXPECT_NE(output.find("\"count\": " + std::to_string(kMessages)), std::string::npos) << output;
    EXPECT_NE(output.find("\"decoded\": " + std::to_string(kMessages)), std::string::npos)
        << output;
    EXPECT_NE(output.find("\"errors\": []"), std::string::npos) << output;
    if (!std::getenv("HX_MCAP_COMPAT_KEEP")) {  // set it to inspect the files
      std::remove(path.c_str());
      std::remove(expect_path.c_str());
    }
  }
}

}  // namespace
}  // namespace hx::recorder
