// hx::SafeType<PubSubType>: a fastddsgen type whose deserialize() never
// throws. Every typed reader and writer registers its type through it
// (topic_io.h).
//
// Why: the PubSubTypes that fastddsgen 2.3 generates catch only Fast CDR's
// NotEnoughMemoryException around the deserialization; a sample whose
// encapsulation header is not plain CDR (e.g. 00 05 00 00 from any writer
// on the topic) makes Cdr::read_encapsulation throw BadParamException, which
// Fast DDS 2.9 does not catch either (eProsima/Fast-DDS-Gen#168): it left
// DataReader::take_next_sample and stopped the node that took it (found by
// tests/fuzz/fuzz_cable_command; one such sample on hx/cable/{platform}/command stopped
// hx_cable_gateway). Returning false instead is what Fast DDS expects of a
// sample that does not deserialize: it drops the sample and goes on with
// the next one.
#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

namespace hx {

template <class PubSubType>
class SafeType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubType::deserialize(payload, data);
    } catch (...) {  // Fast CDR's exceptions (and anything else): the sample is dropped
      return false;
    }
  }
};

}  // namespace hx
