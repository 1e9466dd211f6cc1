// The recorded writer's QoS both ways (recorded_qos.h): what the recorder
// writes of a discovered writer is what the replay offers again, the
// liveliness kinds map to their names and back, and the history depth the
// replay keeps follows the reliability and durability.
#include <gtest/gtest.h>

#include "hx/recorder/recorded_qos.h"

namespace hx::recorder {
namespace {

namespace dds = eprosima::fastdds::dds;

EndpointInfo endpoint(bool reliable, bool transient_local, dds::LivelinessQosPolicyKind liveliness) {
  EndpointInfo e;
  e.topic = "hx/cable/a/state";
  e.type = "hx::CableState";
  e.guid = "0102030405060708090a0b0c|000001c1";
  e.reliable = reliable;
  e.transient_local = transient_local;
  e.deadline_ns = 2'000'000;
  e.liveliness = liveliness;
  e.liveliness_lease_ns = 50'000'000;
  e.exclusive_ownership = true;
  e.ownership_strength = 7;
  return e;
}

TEST(RecordedQos, LivelinessKindsMapToTheirNamesAndBack) {
  for (auto kind : {dds::AUTOMATIC_LIVELINESS_QOS, dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS,
                    dds::MANUAL_BY_TOPIC_LIVELINESS_QOS})
    EXPECT_EQ(liveliness_kind(liveliness_name(kind)), kind);
  EXPECT_STREQ(liveliness_name(dds::MANUAL_BY_TOPIC_LIVELINESS_QOS), "manual_by_topic");
  EXPECT_EQ(liveliness_kind("something else"), dds::AUTOMATIC_LIVELINESS_QOS);
}

TEST(RecordedQos, DescribeKeepsEveryAnnouncedField) {
  const WriterDescription w = describe(endpoint(true, false, dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS));
  EXPECT_EQ(w.topic, "hx/cable/a/state");
  EXPECT_EQ(w.type, "hx::CableState");
  EXPECT_EQ(w.guid, "0102030405060708090a0b0c|000001c1");
  EXPECT_TRUE(w.reliable);
  EXPECT_FALSE(w.transient_local);
  EXPECT_EQ(w.deadline_ns, 2'000'000);
  EXPECT_EQ(w.liveliness, "manual_by_participant");
  EXPECT_EQ(w.liveliness_lease_ns, 50'000'000);
  EXPECT_TRUE(w.exclusive_ownership);
  EXPECT_EQ(w.ownership_strength, 7);
}

TEST(RecordedQos, TheReplayOffersWhatTheRecordedWriterOfferedThroughTheChannelMetadata) {
  for (bool reliable : {false, true})
    for (bool transient_local : {false, true})
      for (auto kind : {dds::AUTOMATIC_LIVELINESS_QOS, dds::MANUAL_BY_TOPIC_LIVELINESS_QOS}) {
        const EndpointInfo e = endpoint(reliable, transient_local, kind);
        const WriterDescription recorded = writer_from_channel(e.topic, channel_metadata(describe(e)));
        const RawWriterQos q = offered_qos(recorded);
        EXPECT_EQ(q.reliable, e.reliable);
        EXPECT_EQ(q.transient_local, e.transient_local);
        EXPECT_EQ(q.deadline_ns, e.deadline_ns);
        EXPECT_EQ(q.liveliness, e.liveliness);
        EXPECT_EQ(q.liveliness_lease_ns, e.liveliness_lease_ns);
        EXPECT_EQ(q.exclusive_ownership, e.exclusive_ownership);
        EXPECT_EQ(q.ownership_strength, e.ownership_strength);
      }
}

TEST(RecordedQos, HistoryDepthOneForBestEffortFourForTransientLocal64ForReliableVolatile) {
  WriterDescription w;
  EXPECT_EQ(offered_qos(w).history_depth, 1);
  w.transient_local = true;
  EXPECT_EQ(offered_qos(w).history_depth, 1);  // best effort keeps the last only
  w.reliable = true;
  EXPECT_EQ(offered_qos(w).history_depth, 4);
  w.transient_local = false;
  EXPECT_EQ(offered_qos(w).history_depth, 64);
}

}  // namespace
}  // namespace hx::recorder
