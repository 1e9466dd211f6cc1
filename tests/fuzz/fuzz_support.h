// Shared helpers of the fuzz targets (tests/fuzz/fuzz_*.cc).
//
// Every target defines LLVMFuzzerTestOneInput (and, when it needs set-up,
// LLVMFuzzerInitialize). They are linked either with libFuzzer
// (-DHX_FUZZ=ON, clang, bench/fuzz.sh) or with replay_main.cc (the normal
// build: a ctest replays the checked-in corpus and the regressions).
//
// Conventions of the harnesses:
//   - an exception the API documents (hx::ConfigError, hx::IdlError,
//     std::invalid_argument, ...) is the correct answer to a bad input and
//     is caught; anything else escaping is a finding (std::terminate);
//   - every invariant the code promises is checked with HX_FUZZ_CHECK,
//     which traps (__builtin_trap: SIGILL, a crash for libFuzzer and for the
//     replay alike) and names the failed condition on stderr first.
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#define HX_FUZZ_CHECK(condition)                                                              \
  do {                                                                                        \
    if (!(condition)) {                                                                       \
      std::fprintf(stderr, "%s:%d: fuzz invariant failed: %s\n", __FILE__, __LINE__, #condition); \
      std::fflush(stderr);                                                                    \
      __builtin_trap();                                                                       \
    }                                                                                         \
  } while (0)

namespace hx::fuzz {

/// x is finite and within [lo, hi].
inline bool within(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }

/// The repository (config/ files): $HX_SOURCE_DIR, else the directory this
/// target was configured from.
inline std::string source_dir() {
  if (const char* env = std::getenv("HX_SOURCE_DIR"); env && *env) return env;
#ifdef HX_FUZZ_SOURCE_DIR
  return HX_FUZZ_SOURCE_DIR;
#else
  return ".";
#endif
}

/// A private scratch directory of this process (created on first use, under
/// $TMPDIR or /tmp), removed at normal exit.
inline const std::string& scratch_dir() {
  static const std::string dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/hx_fuzz_XXXXXX";
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    if (!mkdtemp(buffer.data())) {
      std::perror("hx fuzz: mkdtemp");
      std::abort();
    }
    std::string made(buffer.data());
    static const std::string to_remove = made;
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(to_remove, ignored);
    });
    return made;
  }();
  return dir;
}

/// Writes `size` bytes to `path` (parent directories created).
inline void write_file(const std::string& path, const void* data, std::size_t size) {
  std::error_code ignored;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ignored);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    std::perror(path.c_str());
    std::abort();
  }
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
}
inline void write_file(const std::string& path, const std::string& text) { write_file(path, text.data(), text.size()); }

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "hx fuzz: cannot read %s\n", path.c_str());
    std::abort();
  }
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Splits `text` at the first line that is exactly `marker` (the two files
/// of a two-file input, e.g. a gateway file and the platform file it names):
/// `second` stays empty and `found` false when there is no such line.
struct SplitInput {
  std::string first;
  std::string second;
  bool found = false;
};
inline SplitInput split_at_marker(const std::string& text, const std::string& marker) {
  SplitInput out;
  const std::string line = "\n" + marker + "\n";
  const std::size_t at = text.find(line);
  if (at == std::string::npos) {
    out.first = text;
    return out;
  }
  out.first = text.substr(0, at + 1);
  out.second = text.substr(at + line.size());
  out.found = true;
  return out;
}

}  // namespace hx::fuzz
