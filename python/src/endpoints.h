// The DDS endpoints of the Python module: typed (the fastddsgen type of the
// topic, as every hx component's endpoints) wherever the contract has the
// type, raw CDR otherwise. Writers take the profile's QoS as the
// components' do, data sharing (config/dds/hx_profiles.xml, AUTOMATIC)
// included, which a raw type (no bound: hx/core/raw.h) cannot have.
// Measured (bench/python_env.sh, 2026-12-25): the publish of a wrench
// request took 52 us per answer with raw and with typed writers alike, so
// the write's cost is elsewhere than the transport choice. Readers keep
// data sharing off (a queue of their own: endpoints.cc). Both kinds move
// CDR bytes in and out, so the generic decoder and encoder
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
