// The DDS endpoints of the Python module: typed (the fastddsgen type of the
// topic, as every hx component's) wherever the contract has the type, raw
// CDR otherwise. Why typed: the profiles' data sharing (config/dds/
// hx_profiles.xml, AUTOMATIC) needs a bounded type, and a raw endpoint
// (hx/core/raw.h) has none, so a raw writer reaches a component through the
// shared-memory transport instead: a wrench request from Python took 52 us
// to publish with a raw writer (bench/python_env.sh). Readers keep data
// sharing off (a queue of their own: endpoints.cc).
// Both kinds move CDR bytes in and out, so the generic decoder and encoder
// (hx/cdr_decoder.h, hx/cdr_encoder.h) stay the only code that knows fields.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hx/core/participant.h"
#include "hx/core/raw.h"

namespace hx::python {

class SampleReader {
 public:
  virtual ~SampleReader() = default;
  /// The next sample as CDR (encapsulation first) and its reception time; false when none.
  virtual bool take(RawSample& out, int64_t& receive_ns) = 0;
  virtual uint64_t lost() const = 0;
};

class SampleWriter {
 public:
  virtual ~SampleWriter() = default;
  /// Writes one sample given as CDR; false when DDS refused it.
  virtual bool write(const std::vector<uint8_t>& cdr) = 0;
  virtual int matched() const = 0;
};

/// A reader of `topic` (DDS type `type_name`, "hx::CableState") with `qos`,
/// keeping the newest `depth` samples, signalling `wakeup` on data.
std::unique_ptr<SampleReader> make_reader(Participant& participant, const std::string& topic,
                                          const std::string& type_name, eprosima::fastdds::dds::DataReaderQos qos,
                                          int depth, Wakeup* wakeup);
std::unique_ptr<SampleWriter> make_writer(Participant& participant, const std::string& topic,
                                          const std::string& type_name, const eprosima::fastdds::dds::DataWriterQos& qos);

/// The DDS type names that have typed endpoints (every type of the topic registry).
std::vector<std::string> typed_type_names();

}  // namespace hx::python
