#include "publish_checks.h"

#include <fastrtps/rtps/common/SerializedPayload.h>

#include <cstring>
#include <map>
#include <memory>
#include <mutex>

#include "cable_messages.h"
#include "glove_messages.h"
#include "hx/cable_gateway/command_validation.h"
#include "hx/core/config_path.h"
#include "hx/dexmo_gateway/command_validation.h"
#include "hx/tension/geometry.h"
#include "hx/tension/wrench_request.h"
#include "tension_messages.h"

namespace hx::python {

namespace {

template <class PubSubType>
bool deserialize(const std::vector<uint8_t>& bytes, typename PubSubType::type& out) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  return type.deserialize(&payload, &out);
}

std::string refusal_of(const CheckResult& r, const char* reader) {
  if (!r.accepted)
    return std::string(r.rejected_field ? r.rejected_field : "a field") + ": not accepted by " + reader +
           " (a non-finite number or an unknown value: it would reject the sample)";
  if (r.clamped_values)
    return std::string(r.clamped_field ? r.clamped_field : "a field") + ": out of the range " + reader +
           " accepts (it would clamp it)";
  return "";
}

// The platform geometry of each config file, loaded once.
const tension::Geometry& geometry_of(const std::string& file) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<tension::Geometry>> loaded;
  const std::string path = file.empty() ? default_config_path("cable/platform.yaml") : file;
  std::lock_guard<std::mutex> lock(mutex);
  auto& g = loaded[path];
  if (!g) g = std::make_unique<tension::Geometry>(tension::load_geometry_file(path));
  return *g;
}

}  // namespace

std::string publish_refusal(const std::string& type_name, const std::vector<uint8_t>& bytes,
                            const PublishLimits& limits) {
  if (type_name == "hx::WrenchRequest") {
    hx::WrenchRequest message;
    if (!deserialize<hx::WrenchRequestPubSubType>(bytes, message)) return "not a hx::WrenchRequest";
    tension::WrenchRequest in, out;
    tension::from_message(message, in);
    return refusal_of(
        tension::check_wrench_request(in, tension::wrench_request_limits(geometry_of(limits.platform_config)), out),
        "the tension solver");
  }
  if (type_name == "hx::GloveCommand") {
    hx::GloveCommand message;
    if (!deserialize<hx::GloveCommandPubSubType>(bytes, message)) return "not a hx::GloveCommand";
    dexmo_gateway::GloveCommand in, out;
    dexmo_gateway::from_message(message, in);
    // The most stiffness a glove gateway accepts (its max_stiffness may be lower: it then clamps further).
    return refusal_of(dexmo_gateway::check_glove_command(in, dexmo_gateway::GloveCommandLimits{}, out),
                      "the glove gateway");
  }
  if (type_name == "hx::CableCommand") {
    hx::CableCommand message;
    if (!deserialize<hx::CableCommandPubSubType>(bytes, message)) return "not a hx::CableCommand";
    cable_gateway::CableSetpoint in, out;
    cable_gateway::from_message(message, in);
    return refusal_of(cable_gateway::check_cable_command(
                          in, cable_gateway::cable_command_limits(geometry_of(limits.platform_config)), out),
                      "the cable gateway");
  }
  return "";
}

}  // namespace hx::python
