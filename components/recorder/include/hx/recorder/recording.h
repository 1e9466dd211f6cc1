#pragma once
// RecordingSession: the DDS-free half of the recorder. It maps serialized DDS
// samples (CDR, encapsulation included) of any type to an MCAP file:
//
//   - a Schema per type: encoding "omgidl", data = hx::self_contained_idl(type),
//     name = the type name without a leading "::" (no schema for non-hx types);
//   - a Channel per writer (topic + type + writer GUID): message encoding "cdr",
//     the writer's offered QoS in the channel metadata (see channel_metadata()).
//     MCAP channel metadata cannot change once written, and writers of a topic
//     may appear later with their own QoS, so each writer gets its own channel;
//     readers (Foxglove, hx info) group channels by topic name;
//   - log_time = reception time, publish_time = the writer's source timestamp
//     (CLOCK_REALTIME ns), sequence = 1, 2, ... per channel;
//   - per-writer statistics of header.seq gaps (every hx type starts with
//     SampleHeader; verified on the first sample of each writer with the IDL
//     decoder, other types are just counted).
//
// The node (node/recorder_main.cc) feeds it from DDS; tests and benchmarks feed
// it directly. Not thread-safe: one thread owns a session.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hx/recorder/mcap_format.h"
#include "hx/recorder/mcap_writer.h"

namespace hx {
class IdlTypes;
}

namespace hx::recorder {

/// One writer as announced in discovery: what its channel records.
struct WriterDescription {
  std::string topic;
  std::string type;  ///< DDS type name, e.g. "hx::Signal"
  std::string guid;  ///< "prefix|entity" in hex
  bool reliable = false;
  bool transient_local = false;
  int64_t deadline_ns = -1;  ///< -1: infinite
  std::string liveliness = "automatic";  ///< automatic, manual_by_participant, manual_by_topic
  int64_t liveliness_lease_ns = -1;      ///< -1: infinite
  bool exclusive_ownership = false;
  int32_t ownership_strength = 0;

  bool operator==(const WriterDescription& other) const;
};

/// Channel metadata keys written by the recorder.
namespace metadata_key {
inline constexpr const char* kType = "dds_type";
inline constexpr const char* kWriterGuid = "writer_guid";
inline constexpr const char* kReliability = "reliability";        // reliable | best_effort
inline constexpr const char* kDurability = "durability";          // volatile | transient_local
inline constexpr const char* kDeadlineNs = "deadline_ns";         // -1: infinite
inline constexpr const char* kLiveliness = "liveliness";          // automatic | manual_by_*
inline constexpr const char* kLivelinessLeaseNs = "liveliness_lease_ns";
inline constexpr const char* kOwnership = "ownership";            // shared | exclusive
inline constexpr const char* kOwnershipStrength = "ownership_strength";
}  // namespace metadata_key

/// The channel metadata of a writer (QoS, type, GUID).
KeyValueMap channel_metadata(const WriterDescription& writer);
/// The inverse of channel_metadata(). Throws std::invalid_argument naming the key and
/// value when a key is missing or malformed.
WriterDescription writer_from_channel(const std::string& topic, const KeyValueMap& metadata);

/// The MCAP schema name of a DDS type name ("::hx::Signal" -> "hx::Signal").
std::string schema_name_of(const std::string& dds_type);

/// header.seq of an hx sample: the first 8 bytes after the 4-byte encapsulation,
/// in the encapsulation's byte order. False when the sample is too short or the
/// encapsulation is not plain CDR (0x0000 / 0x0001).
bool read_header_seq(const uint8_t* data, std::size_t size, uint64_t& seq);

/// The input seq an hx answer echoes (hx::SeqEcho of the registry,
/// hx/core/topic_registry.h): the `word_after_header`-th 8-byte field after
/// the SampleHeader, found past the header's source string, without
/// decoding. False as read_header_seq(), or when the sample is too short.
bool read_echo_seq(const uint8_t* data, std::size_t size, std::size_t word_after_header, uint64_t& seq);
/// Sets that field in place (replay into a component: a held input made the
/// answer to the component's own output). False as read_echo_seq().
bool write_echo_seq(uint8_t* data, std::size_t size, std::size_t word_after_header, uint64_t seq);

/// Gaps in a writer's header.seq (+1 per sample, from 1).
struct SeqStatistics {
  uint64_t received = 0;
  uint64_t first_seq = 0;
  uint64_t last_seq = 0;
  uint64_t gaps = 0;          ///< times seq jumped forward by more than 1
  uint64_t missing = 0;       ///< samples skipped by those jumps
  uint64_t out_of_order = 0;  ///< seq not above the last one (duplicate or reordered)

  void add(uint64_t seq);
};

/// Silences of a writer: intervals between its samples' receptions longer
/// than max(250 ms, 5 x its usual interval), e.g. a link cut or a writer
/// that stopped and came back. Its usual interval is a running mean of the
/// intervals that were not silences (after 10 samples).
struct SilenceStatistics {
  static constexpr int64_t kMinSilenceNs = 250'000'000;
  uint64_t silences = 0;
  int64_t longest_ns = 0;  ///< the longest silence
  int64_t last_ns = 0;
  double mean_interval_ns = 0.0;
  uint64_t intervals = 0;

  void add(int64_t reception_ns);
};

/// The Metadata record of per-writer statistics that a closed recording ends
/// with: key "channel ID", value writer_statistics_text() ("topic=.. received=..
/// first_seq=.. last_seq=.. gaps=.. missing=.. out_of_order=.. silences=..
/// longest_silence_ms=..", the seq fields only for types with a SampleHeader).
inline constexpr const char* kWriterStatisticsMetadata = "hx.recorder.writers";
std::string writer_statistics_text(const std::string& topic, const SeqStatistics& seq, bool has_header_seq,
                                   const SilenceStatistics& silence);

struct RecordingOptions {
  McapWriterOptions mcap;                    ///< zstd, 1 MiB chunks by default
  int64_t flush_interval_ns = 1'000'000'000;  ///< flush_if_due() closes the open chunk this often
};

struct RecordingStatistics {
  uint64_t messages = 0;          ///< recorded (written to the MCAP writer)
  uint64_t payload_bytes = 0;     ///< sum of the recorded payload sizes
  uint64_t messages_in_file = 0;  ///< in chunks already handed to the sink
  uint64_t file_bytes = 0;        ///< bytes handed to the sink
  uint32_t chunks = 0;
  uint32_t channels = 0;
  uint32_t topics = 0;
};

class RecordingSession {
 public:
  using WriterId = uint32_t;

  /// Takes ownership of an open writer. `idl_types` (hx types) is used to check that
  /// a type starts with SampleHeader; nullptr parses hx::all_idl() once.
  explicit RecordingSession(std::unique_ptr<McapWriter> writer, RecordingOptions options = {},
                            std::shared_ptr<const IdlTypes> idl_types = nullptr);
  ~RecordingSession();
  RecordingSession(const RecordingSession&) = delete;
  RecordingSession& operator=(const RecordingSession&) = delete;

  /// Adds the channel of a writer (and its type's schema, once per type). A writer
  /// already added (same GUID, topic and type) returns its id.
  WriterId add_writer(const WriterDescription& writer);
  /// The id of a writer added before, or -1.
  int64_t find_writer(const std::string& guid, const std::string& topic) const;

  /// Records one sample of `writer`. Times are CLOCK_REALTIME ns. No allocation
  /// once the chunk buffers have grown.
  void record(WriterId writer, const uint8_t* data, std::size_t size, int64_t reception_ns, int64_t source_ns);

  /// Closes the open chunk when flush_interval_ns passed since the last flush (or
  /// chunk written). Returns true when it flushed.
  bool flush_if_due(int64_t now_ns);
  void flush(int64_t now_ns = 0);
  /// Writes a Metadata record "hx.recorder.writers" (per-writer seq statistics) and
  /// closes the file (summary, footer).
  void close();
  /// Closes the current file (as close()) and goes on in `next` (split
  /// recordings): every writer keeps its WriterId, its channel is declared
  /// again in the new file, and its seq and silence statistics start again
  /// (each file's describe that file). statistics().messages stays the total.
  void rotate(std::unique_ptr<McapWriter> next);
  /// Files written to so far (1 + rotations).
  uint32_t files() const { return files_; }

  struct WriterState {
    WriterDescription description;
    uint16_t channel_id = 0;
    bool has_header_seq = false;  ///< known after the first sample
    bool checked_header = false;
    uint32_t mcap_sequence = 0;
    SeqStatistics seq;
    SilenceStatistics silence;
  };
  const std::vector<WriterState>& writers() const { return writers_; }
  const RecordingStatistics& statistics() const { return statistics_; }
  McapWriter& mcap() { return *writer_; }

 private:
  bool type_has_header(const std::string& type, const uint8_t* data, std::size_t size);

  std::unique_ptr<McapWriter> writer_;
  RecordingOptions options_;
  std::shared_ptr<const IdlTypes> idl_types_;
  std::vector<WriterState> writers_;
  std::vector<std::pair<std::string, uint16_t>> schemas_;  // type -> schema id
  std::vector<std::string> topics_;
  RecordingStatistics statistics_;
  int64_t last_flush_ns_ = 0;
  uint32_t last_chunk_count_ = 0;
  uint32_t files_ = 1;
  uint16_t schema_for(const std::string& type);
};

}  // namespace hx::recorder
