// SIGINT / SIGTERM handling: the handler only sets an atomic flag; loops and
// waits poll it (every loop checks it at least every 50 ms), so a node stops
// cleanly well within 100 ms.
#pragma once

#include <atomic>

namespace hx {

/// Installs the SIGINT/SIGTERM handler (idempotent) and returns the flag it sets.
const std::atomic<bool>& install_stop_handler();
/// The flag, also settable by code (e.g. a --duration timer).
std::atomic<bool>& stop_flag();
void request_stop();

}  // namespace hx

namespace hx {

/// Ends the process once every DDS entity is deleted: flushes the logs and
/// standard streams, then _exit(code). Skips the static destructors of the
/// middleware, which take ~100 ms and would break the 100 ms stop budget.
[[noreturn]] void exit_process(int code);

}  // namespace hx
