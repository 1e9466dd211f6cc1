// A recording as tables: per topic, every message decoded into flat columns
// (hx/cdr_columns.h) beside its log time, in log-time order. What
// hx.Recording (python/) and `hx export --csv` read. Channels of the same
// topic (one per recorded writer) are one table. Types are decoded from the
// recording's own omgidl schemas, so that a file keeps decoding after the
// contract changes; a schema that does not parse falls back to the IDL
// built into this hx.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hx/cdr_columns.h"
#include "hx/recorder/mcap_reader.h"

namespace hx::recorder {

struct TopicTable {
  std::string topic;
  std::string type;                       ///< schema name, "hx::CableState"
  std::vector<uint64_t> log_time_ns;      ///< one per decoded row
  std::unique_ptr<CdrTable> table;        ///< nullptr: no hx schema (not decoded)
  uint64_t undecoded = 0;                 ///< messages that did not decode (bad bytes)
  std::string first_error;                ///< why the first of them did not
};

/// Every message of `topics` (empty: every topic) of `reader`, decoded.
/// A topic named that the recording does not hold throws std::invalid_argument
/// listing the recorded ones.
std::vector<TopicTable> read_topic_tables(McapReader& reader, const std::vector<std::string>& topics = {});

}  // namespace hx::recorder
