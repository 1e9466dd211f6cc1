// A recording's messages as their IDL types, for the tests that judge a lab
// by the workstation's MCAP file (multihost_test, two_people_test).
#pragma once

#include <algorithm>
#include <cstdint>

#include "hx/recorder/mcap_reader.h"

namespace hx::test {

/// The message's CDR payload deserialized into `out`; false when it is not one.
template <class PubSubType>
bool decode(const recorder::MessageView& m, typename PubSubType::type& out) {
  static PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(m.size));
  std::copy(m.data, m.data + m.size, payload.data);
  payload.length = static_cast<uint32_t>(m.size);
  return type.deserialize(&payload, &out);
}

}  // namespace hx::test
