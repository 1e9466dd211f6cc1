// Replays fuzz inputs without libFuzzer (the normal gcc build): calls
// LLVMFuzzerTestOneInput on every regular file of the directories (searched
// recursively, in name order) and files given on the command line. A crash
// or a failed invariant kills the process, so the ctest fails naming the
// input it was on (printed before each run).
//
//   build/bin/fuzz_cdr_decoder tests/fuzz/corpus/cdr_decoder tests/fuzz/regressions/cdr_decoder
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int* argc, char*** argv);

namespace {

const char* current_input = nullptr;

// On a crash (trap, segfault, abort): which input it was, then the default action.
void report_crash(int signal_number) {
  if (current_input) {
    const char prefix[] = "\nfuzz replay: crashed on input ";
    (void)!write(2, prefix, sizeof(prefix) - 1);
    (void)!write(2, current_input, std::strlen(current_input));
    (void)!write(2, "\n", 1);
  }
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

/// The inputs named on the command line (a directory: every file in it,
/// sorted); libFuzzer's flags are ignored. False when one names nothing.
bool collect_inputs(int argc, char** argv, std::vector<std::filesystem::path>& inputs, bool& verbose) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-v" || arg == "--verbose") {
      verbose = true;
      continue;
    }
    if (!arg.empty() && arg[0] == '-') continue;  // libFuzzer flags (-runs=N, ...) are ignored
    const std::filesystem::path path(arg);
    std::error_code error;
    if (std::filesystem::is_directory(path, error)) {
      std::vector<std::filesystem::path> files;
      for (const auto& entry : std::filesystem::recursive_directory_iterator(path))
        if (entry.is_regular_file()) files.push_back(entry.path());
      std::sort(files.begin(), files.end());
      inputs.insert(inputs.end(), files.begin(), files.end());
    } else if (std::filesystem::is_regular_file(path, error)) {
      inputs.push_back(path);
    } else {
      std::fprintf(stderr, "%s: no file or directory '%s'\n", argv[0], arg.c_str());
      return false;
    }
  }
  return true;
}

/// Runs the target on one input; its size in bytes.
std::size_t replay(const std::filesystem::path& path, bool verbose) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (verbose) std::fprintf(stderr, "replaying %s (%zu bytes)\n", path.c_str(), content.size());
  // A copy of exactly the input's size, as libFuzzer passes it (ASan, when
  // enabled, then catches a read one past the end).
  std::vector<std::uint8_t> data(content.begin(), content.end());
  current_input = path.c_str();
  LLVMFuzzerTestOneInput(data.empty() ? nullptr : data.data(), data.size());
  current_input = nullptr;
  return data.size();
}

}  // namespace

int main(int argc, char** argv) {
  for (int s : {SIGILL, SIGSEGV, SIGBUS, SIGABRT, SIGFPE}) ::signal(s, report_crash);
  if (LLVMFuzzerInitialize) LLVMFuzzerInitialize(&argc, &argv);
  bool verbose = false;
  std::vector<std::filesystem::path> inputs;
  if (!collect_inputs(argc, argv, inputs, verbose)) return 2;
  const auto start = std::chrono::steady_clock::now();
  std::size_t bytes = 0;
  for (const auto& path : inputs) bytes += replay(path, verbose);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s: %zu inputs (%zu bytes) replayed in %.2f s, no crash\n", argv[0], inputs.size(), bytes, seconds);
  return 0;
}
