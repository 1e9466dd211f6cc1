// Recordings for the replay engine's tests: hx samples serialized as Fast
// DDS writes them, recorded with RecordingSession into a file under /tmp.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "hx/cablePubSubTypes.h"
#include "hx/core/stop.h"
#include "hx/recorder/mcap_reader.h"
#include "hx/recorder/mcap_writer.h"
#include "hx/recorder/recording.h"

namespace hx::recorder::test {

template <class PubSubType>
std::vector<uint8_t> serialize(typename PubSubType::type& sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

template <class PubSubType>
bool deserialize(const std::vector<uint8_t>& bytes, typename PubSubType::type& out) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<uint32_t>(bytes.size());
  return type.deserialize(&payload, &out);
}

inline std::vector<uint8_t> cable_state(uint64_t seq) {
  hx::CableState s;
  s.header().seq(seq);
  s.header().source("cable_gateway");
  for (int i = 0; i < 8; ++i) s.tension_n()[i] = 1.0 + i;
  return serialize<hx::CableStatePubSubType>(s);
}

inline std::vector<uint8_t> cable_command(uint64_t seq, uint64_t state_seq, double tension, uint64_t wrench_seq = 0,
                                          bool fresh = false) {
  hx::CableCommand c;
  c.header().seq(seq);
  c.header().source("tension_solver");
  c.cable_state_seq(state_seq);
  c.wrench_seq(wrench_seq);
  c.wrench_fresh(fresh);
  for (int i = 0; i < 8; ++i) c.tension_n()[i] = tension + i;
  return serialize<hx::CableCommandPubSubType>(c);
}

inline std::vector<uint8_t> effector(uint64_t seq, uint64_t state_seq) {
  hx::EffectorState e;
  e.header().seq(seq);
  e.header().source("tension_solver");
  e.cable_state_seq(state_seq);
  e.grasp_radius_m(0.03);
  return serialize<hx::EffectorStatePubSubType>(e);
}

inline std::vector<uint8_t> wrench_request(uint64_t seq, uint64_t effector_seq, double force) {
  hx::WrenchRequest w;
  w.header().seq(seq);
  w.header().source("demo_environment");
  w.effector_seq(effector_seq);
  w.force_n().x(force);
  return serialize<hx::WrenchRequestPubSubType>(w);
}

/// A recording in a file of its own, removed at the end.
class TestRecording {
 public:
  TestRecording() : path_("/tmp/hx_replay_test_" + std::to_string(getpid()) + "_" + std::to_string(++count()) + ".mcap") {
    session_ = std::make_unique<RecordingSession>(McapWriter::openFile(path_));
  }
  ~TestRecording() { std::remove(path_.c_str()); }
  TestRecording(const TestRecording&) = delete;
  TestRecording& operator=(const TestRecording&) = delete;

  /// A writer of `topic` (reliable volatile unless told).
  RecordingSession::WriterId writer(const std::string& topic, const std::string& type, bool reliable = true) {
    WriterDescription w;
    w.topic = topic;
    w.type = type;
    w.guid = "0102030405060708090a0b0c|0000" + std::to_string(100 + ++writers_) + "03";
    w.reliable = reliable;
    return session_->add_writer(w);
  }
  /// One sample logged at `log_time_ns`.
  void add(RecordingSession::WriterId writer, uint64_t log_time_ns, const std::vector<uint8_t>& bytes) {
    session_->record(writer, bytes.data(), bytes.size(), static_cast<int64_t>(log_time_ns),
                     static_cast<int64_t>(log_time_ns));
  }
  /// Closes the file and opens it for reading.
  McapReader& read() {
    if (session_) {
      session_->close();
      session_.reset();
      reader_ = std::make_unique<McapReader>(McapReader::openFile(path_));
    }
    return *reader_;
  }
  const std::string& path() const { return path_; }

 private:
  static int& count() {
    static int n = 0;
    return n;
  }
  std::string path_;
  int writers_ = 0;
  std::unique_ptr<RecordingSession> session_;
  std::unique_ptr<McapReader> reader_;
};

/// Clears hx::stop_flag() (a quit request sets it) around a test.
struct StopFlagReset {
  StopFlagReset() { stop_flag().store(false); }
  ~StopFlagReset() { stop_flag().store(false); }
};

}  // namespace hx::recorder::test
