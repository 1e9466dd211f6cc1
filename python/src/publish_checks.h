// The checks a sample published from Python passes before it is written:
// for the inputs that drive a device (the wrench request, the glove
// command, the cable command), the validation unit of the component that
// reads it (hx/core/field_check.h), run on the very bytes to be sent. Where
// that component would reject the sample (a non-finite number) or clamp a
// field (out of its range), Python raises naming the field, and nothing
// reaches the wire: an experiment script learns of its mistake rather than
// the device quietly rendering something else.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hx::python {

struct PublishLimits {
  std::string platform_config;  // the platform's geometry (the wrench and cable limits); empty: the default
};

/// "" when `bytes` (a `type_name` sample) passes its reader's checks, else
/// why not: "force_n.x: 1e+06 is out of the range the tension solver
/// accepts (it would clamp it)". Types without a validation unit pass.
std::string publish_refusal(const std::string& type_name, const std::vector<uint8_t>& bytes,
                            const PublishLimits& limits);

}  // namespace hx::python
