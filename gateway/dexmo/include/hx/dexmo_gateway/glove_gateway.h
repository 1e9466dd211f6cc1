// The glove gateway's library core, shaped like the cable's CableGateway:
// one driver behind the command safety, in the device lifecycle
// (configure → activate → guard → write → read → deactivate; hx/core/device.h).
// The node (node/main.cc, DDS) calls submit_command() for every
// hx/glove/{glove}/command sample as it arrives (on the middleware's thread) and
// cycle() at the device rate, publishing the reading as hx/glove/{glove}/state.
//
// Each cycle writes the guarded command (the newest accepted one; stiffness
// 0 everywhere once none was accepted for safety.command_timeout_ms), then
// reads the device. The glove takes a command and reports what it applies
// (GloveReading::applied_*; the Dexmo latches force commands at its own
// rate and applies a release at once, like its torque-off), so the state
// read after the write is the device's own account of the command just
// written: a safe state shows in the same state. (Reading first would report
// every command, and the safe state, one device period late: the glove's
// reported safe state came 119.6 ms after the last command instead of
// 109.6 ms in glove_on_platform_test, whose bound is 125 ms.) The cable
// gateway reads first: its state reports the period its units just ran.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>

#include "hx/dexmo_gateway/command_safety.h"
#include "hx/dexmo_gateway/glove_driver.h"

namespace hx::dexmo_gateway {

struct GloveCycleResult {
  DriverStatus read_status = DriverStatus::not_configured;
  DriverStatus write_status = DriverStatus::not_configured;
  bool ok() const { return read_status == DriverStatus::ok && write_status == DriverStatus::ok; }
  /// The first status that is not ok (ok when both are).
  DriverStatus status() const { return read_status != DriverStatus::ok ? read_status : write_status; }
};

class GloveGateway {
 public:
  /// Takes a driver that its loader has configured (make_glove_driver).
  GloveGateway(std::unique_ptr<GloveDriver> driver, const SafetyConfig& safety);
  GloveGateway(const GloveGateway&) = delete;
  GloveGateway& operator=(const GloveGateway&) = delete;

  /// Activates the driver (command = state: every finger without force) and
  /// reads it once; !ok names what failed.
  ConfigureResult configure(std::int64_t now_ns);
  /// Every finger without force, before the process exits.
  DriverStatus deactivate(std::int64_t now_ns) { return driver_->deactivate(now_ns); }

  /// A command, checked field by field (CommandSafety); false when rejected.
  /// May run on another thread than cycle(): the safety is locked for its
  /// own bounded work only, never across the driver's read or write.
  bool submit_command(std::int64_t now_ns, const GloveCommand& command);
  /// Why the last command was rejected or clamped (the field); call from
  /// the thread that submits.
  const CheckResult& last_check() const { return safety_.last_check(); }
  /// One cycle: write the guarded command, then read the device into
  /// `reading`. Never throws, never allocates.
  GloveCycleResult cycle(std::int64_t now_ns, GloveReading& reading);

  /// The safety's counters as of the last cycle (timed_out: in the safe state).
  const SafetyCounters& safety_counters() const { return counters_; }
  /// The command written in the last cycle (after the safety).
  const GloveCommand& last_command() const { return output_; }
  GloveDriver& driver() { return *driver_; }

 private:
  std::unique_ptr<GloveDriver> driver_;
  std::mutex safety_mutex_;  // guards safety_ (submit_command vs cycle)
  CommandSafety safety_;
  // The cycle's.
  GloveCommand output_;
  SafetyCounters counters_;
};

}  // namespace hx::dexmo_gateway
