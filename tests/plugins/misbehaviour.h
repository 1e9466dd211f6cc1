// What a test plugin does wrong, chosen by its configuration section (the
// gateway file's driver: mapping), for the containment tests
// (tests/driver_plugin_test.cc):
//   configure_fails: true        configure() returns !ok with a message
//   configure_throws: true       configure() throws
//   throw_in_activate: true      activate() throws
//   hardware_error_in_activate   activate() returns hardware_error
//   throw_in_read_after: N       the N-th read() (1-based) and later throw
//   throw_in_write_after: N      the N-th write() and later throw
//   hardware_error_after: N      the N-th read() and later return hardware_error
//   overrun_us: U, overrun_after: N   from the N-th read() on, each read() takes U us
//   deactivate_marker: FILE      each deactivate() appends "deactivate" to FILE
// Plain and blocking on purpose: a driver must not do any of this.
#pragma once

#include <chrono>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "hx/core/config.h"
#include "hx/core/device.h"

namespace hx::test {

class Misbehaviour {
 public:
  hx::ConfigureResult configure(const hx::ConfigNode& section) {
    section.expect_only_keys({"plugin", "configure_fails", "configure_throws", "throw_in_activate",
                              "hardware_error_in_activate", "throw_in_read_after", "throw_in_write_after",
                              "hardware_error_after", "overrun_us", "overrun_after", "deactivate_marker"});
    if (section.get_or<bool>("configure_throws", false)) throw std::runtime_error("misbehaving: configure throws");
    if (section.get_or<bool>("configure_fails", false))
      return {false, section.file() + ":" + std::to_string(section.line()) + ": misbehaving: configure_fails is set"};
    throw_in_activate_ = section.get_or<bool>("throw_in_activate", false);
    hardware_error_in_activate_ = section.get_or<bool>("hardware_error_in_activate", false);
    throw_in_read_after_ = section.get_or<std::int64_t>("throw_in_read_after", 0);
    throw_in_write_after_ = section.get_or<std::int64_t>("throw_in_write_after", 0);
    hardware_error_after_ = section.get_or<std::int64_t>("hardware_error_after", 0);
    overrun_us_ = section.get_or<std::int64_t>("overrun_us", 0);
    overrun_after_ = section.get_or<std::int64_t>("overrun_after", 1);
    marker_ = section.get_or<std::string>("deactivate_marker", "");
    return {true, ""};
  }
  hx::DriverStatus activate() {
    if (throw_in_activate_) throw std::runtime_error("misbehaving: activate throws");
    return hardware_error_in_activate_ ? hx::DriverStatus::hardware_error : hx::DriverStatus::ok;
  }
  /// Before a read (the gateway's first read is part of its activation).
  hx::DriverStatus read() {
    ++reads_;
    if (throw_in_read_after_ > 0 && reads_ >= throw_in_read_after_)
      throw std::runtime_error("misbehaving: read " + std::to_string(reads_) + " throws");
    if (overrun_us_ > 0 && reads_ >= overrun_after_)
      std::this_thread::sleep_for(std::chrono::microseconds(overrun_us_));
    if (hardware_error_after_ > 0 && reads_ >= hardware_error_after_) return hx::DriverStatus::hardware_error;
    return hx::DriverStatus::ok;
  }
  hx::DriverStatus write() {
    ++writes_;
    if (throw_in_write_after_ > 0 && writes_ >= throw_in_write_after_)
      throw std::runtime_error("misbehaving: write " + std::to_string(writes_) + " throws");
    return hx::DriverStatus::ok;
  }
  void deactivated() const {
    if (!marker_.empty()) std::ofstream(marker_, std::ios::app) << "deactivate after " << reads_ << " reads\n";
  }

 private:
  bool throw_in_activate_ = false, hardware_error_in_activate_ = false;
  std::int64_t throw_in_read_after_ = 0, throw_in_write_after_ = 0, hardware_error_after_ = 0;
  std::int64_t overrun_us_ = 0, overrun_after_ = 1;
  std::string marker_;
  std::int64_t reads_ = 0, writes_ = 0;
};

}  // namespace hx::test
