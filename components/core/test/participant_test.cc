// Checks the participant and QoS profiles: every named profile exists in the
// project's XML, an unknown profile gets a message naming it, the file and
// the known names, and a typed writer/reader pair exchanges a sample.
#include <gtest/gtest.h>

#include <thread>

#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "hx/demoPubSubTypes.h"

namespace hx {
namespace {

ParticipantOptions test_options() {
  ParticipantOptions o;
  o.domain_id = 41;
  o.name = "participant_test";
  return o;
}

TEST(Participant, EveryNamedQosProfileExists) {
  Participant p(test_options());
  for (const char* profile : kQosProfiles) {
    EXPECT_NO_THROW(p.writer_qos(profile)) << profile;
    EXPECT_NO_THROW(p.reader_qos(profile)) << profile;
  }
  EXPECT_EQ(p.writer_qos("control_fast").reliability().kind, eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS);
  // No DDS deadline or liveliness lease on the control topics: hx watches
  // the deadline (hx/core/deadline_watch.h) without a timer per sample.
  for (const char* profile : {"control_fast", "control_slow"}) {
    EXPECT_EQ(p.writer_qos(profile).deadline().period, eprosima::fastrtps::c_TimeInfinite) << profile;
    EXPECT_EQ(p.reader_qos(profile).deadline().period, eprosima::fastrtps::c_TimeInfinite) << profile;
    EXPECT_EQ(p.writer_qos(profile).liveliness().lease_duration, eprosima::fastrtps::c_TimeInfinite) << profile;
  }
  EXPECT_EQ(input_deadline_ns("control_fast"), 2'000'000);
  EXPECT_EQ(input_deadline_ns("control_slow"), 100'000'000);
  EXPECT_EQ(input_deadline_ns("latched"), 0);
  EXPECT_EQ(p.reader_qos("latched").durability().kind, eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(p.reader_qos("control_slow").reliability().kind, eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS);
}

TEST(Participant, UnknownQosProfileMessageNamesProfileFileAndKnownNames) {
  Participant p(test_options());
  try {
    p.writer_qos("control_fats");
    FAIL() << "no error";
  } catch (const DdsError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("unknown QoS profile 'control_fats'"), std::string::npos) << message;
    EXPECT_NE(message.find("hx_profiles.xml"), std::string::npos) << message;
    EXPECT_NE(message.find("(known: control_fast, control_slow, latched, diagnostics)"), std::string::npos) << message;
  }
}

TEST(Participant, UnknownParticipantProfileAndMissingFileAreNamed) {
  ParticipantOptions o = test_options();
  o.participant_profile = "nope";
  EXPECT_THROW(
      {
        try {
          Participant p(o);
        } catch (const DdsError& e) {
          EXPECT_NE(std::string(e.what()).find("unknown participant profile 'nope'"), std::string::npos);
          throw;
        }
      },
      DdsError);
  o = test_options();
  o.profiles_file = "/nonexistent/profiles.xml";
  EXPECT_THROW(Participant p(o), DdsError);
}

TEST(TopicIo, WriterAndReaderExchangeAStampedSample) {
  Participant p(test_options());
  Wakeup wakeup;
  Reader<hx::SignalPubSubType> reader(p, "hx/test/signal", "control_slow", &wakeup);
  Writer<hx::SignalPubSubType> writer(p, "hx/test/signal", "control_slow", "participant_test");
  for (int i = 0; i < 200 && writer.matched_readers() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(writer.matched_readers(), 1);
  hx::Signal out;
  out.value(4.25);
  ASSERT_TRUE(writer.write(out));
  ASSERT_TRUE(wakeup.wait_for(std::chrono::seconds(2)));
  hx::Signal in;
  ASSERT_TRUE(reader.take_latest(in));
  EXPECT_EQ(in.value(), 4.25);
  EXPECT_EQ(in.header().seq(), 1u);
  EXPECT_EQ(std::string(in.header().source().c_str()), "participant_test");
  EXPECT_GT(in.header().stamp_ns(), 0);
}

TEST(TopicIo, SameTopicWithAnotherTypeIsRefused) {
  Participant p(test_options());
  Writer<hx::SignalPubSubType> writer(p, "hx/test/typed", "control_slow", "t");
  EXPECT_THROW((Writer<hx::PingPubSubType>(p, "hx/test/typed", "control_slow", "t")), DdsError);
}

}  // namespace
}  // namespace hx
