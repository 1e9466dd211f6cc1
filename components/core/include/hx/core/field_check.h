// Checking every field of an input message before it drives a device.
//
// A validation unit (one per command family: the cable command, the glove
// command, the wrench request) walks each field of an input once through a
// FieldCheck:
//   - a non-finite number rejects the whole input (the first such field is
//     named, for the counter and the log);
//   - a finite number outside its documented range is clamped into it and
//     counted;
//   - an enumeration outside its known values rejects the input.
// Why reject rather than clamp a NaN: std::clamp(NaN, lo, hi) returns NaN,
// and there is no value a NaN could be clamped to that the sender meant.
// The checks never allocate and never throw (they run in 1 kHz paths).
#pragma once

#include <cmath>
#include <cstdint>

namespace hx {

/// The outcome of one input's validation.
struct CheckResult {
  bool accepted = true;
  std::uint32_t clamped_values = 0;   // finite values moved into their range
  const char* rejected_field = nullptr;  // the first field that rejected it
  const char* clamped_field = nullptr;   // the first field clamped (a publisher that refuses rather than clamps names it)
};

class FieldCheck {
 public:
  /// A finite value clamped into [lo, hi] (counted when it moved); a
  /// non-finite value rejects the input and is returned as lo, so that the
  /// caller's copy never holds it.
  double clamp(double value, double lo, double hi, const char* field) {
    if (!std::isfinite(value)) {
      reject(field);
      return lo;
    }
    if (value < lo || value > hi) {
      ++result_.clamped_values;
      if (!result_.clamped_field) result_.clamped_field = field;
      return value < lo ? lo : hi;
    }
    return value;
  }
  /// A value that must be finite but has no range here (unused, or checked by its user).
  void finite(double value, const char* field) {
    if (!std::isfinite(value)) reject(field);
  }
  /// An enumeration (raw octet from the wire) with `count` known values 0..count-1.
  bool known(std::uint8_t value, std::uint8_t count, const char* field) {
    if (value < count) return true;
    reject(field);
    return false;
  }
  void reject(const char* field) {
    if (result_.accepted) result_.rejected_field = field;
    result_.accepted = false;
  }

  bool accepted() const { return result_.accepted; }
  const CheckResult& result() const { return result_; }

 private:
  CheckResult result_;
};

/// A finite value clamped into [lo, hi]; `fallback` (itself in range) when
/// the value is not finite. For the arithmetic of inner loops and filters,
/// where std::clamp would pass a NaN through.
inline double clamp_finite(double value, double lo, double hi, double fallback) {
  if (!std::isfinite(value)) return fallback;
  return value < lo ? lo : (value > hi ? hi : value);
}

}  // namespace hx
