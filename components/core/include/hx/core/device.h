// One device lifecycle for every gateway (ros2_control's SystemInterface;
// conventions.md 3), and the counters every gateway keeps.
//
//   configure(section)     validates the driver's own configuration section
//                          and opens the link; never throws (the message
//                          names file:line when !ok)
//   activate(now)          starts with command = state: the device holds
//                          what it does now, without force of its own
//   read(now, reading)     each cycle, the latest sensor values
//   write(now, command)    each cycle, the (already guarded) command
//   deactivate(now)        the device's safe output (cable: every string at
//                          Tmin; glove: no stiffness), before the process exits
// read/write return a status and never throw or allocate. What only a
// simulation knows comes through ground_truth(), and what only a simulation
// takes from the simulated world beside its commands (the glove's wearer
// closing the hand) through sim_input(): both nullptr for hardware, never a
// dynamic_cast. A driver owns hardware: no copies.
#pragma once

#include <cstdint>
#include <string>

#include "hx/core/config.h"

namespace hx {

enum class DriverStatus : std::uint8_t {
  ok = 0,
  not_configured = 1,   // configure() / activate() has not succeeded
  invalid_command = 2,  // a non-finite value: ignored, the last command kept
  hardware_error = 3,
};
const char* to_string(DriverStatus status);

struct ConfigureResult {
  bool ok = false;
  std::string message;  // "file:line: key: ..." when !ok
};

/// The sim_input() of a device whose simulation takes nothing from outside.
struct NoSimInput {};

template <class ReadingT, class CommandT, class TruthT, class SimInputT = NoSimInput>
class DeviceDriver {
 public:
  using Reading = ReadingT;
  using Command = CommandT;
  using Truth = TruthT;
  using SimInput = SimInputT;

  DeviceDriver() = default;
  DeviceDriver(const DeviceDriver&) = delete;
  DeviceDriver& operator=(const DeviceDriver&) = delete;
  virtual ~DeviceDriver() = default;

  virtual ConfigureResult configure(const ConfigNode& section) = 0;
  virtual DriverStatus activate(std::int64_t now_ns) = 0;
  virtual DriverStatus read(std::int64_t now_ns, Reading& reading) = 0;
  virtual DriverStatus write(std::int64_t now_ns, const Command& command) = 0;
  virtual DriverStatus deactivate(std::int64_t now_ns) = 0;
  /// What only a simulation knows (tests, hx/cable/{platform}/sim_truth); nullptr for hardware.
  virtual const Truth* ground_truth() const { return nullptr; }
  /// What a simulation takes from the simulated world, read by its next
  /// cycle (set from the gateway's loop thread); nullptr for hardware.
  virtual SimInput* sim_input() { return nullptr; }
};

/// The safety counters of a gateway (in its state topic and ComponentStatus).
struct DeviceCounters {
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_rejected_non_finite = 0;  // a non-finite value or an unknown enumeration
  std::uint64_t values_clamped = 0;                // values moved into their documented range
  std::uint64_t cycles_slew_limited = 0;           // cycles whose output was rate limited
  std::uint64_t timeouts = 0;                      // entries into the safe state (no command in time)
  std::uint64_t cycles_timed_out = 0;
  bool timed_out = false;                          // in the safe state now
};

}  // namespace hx
