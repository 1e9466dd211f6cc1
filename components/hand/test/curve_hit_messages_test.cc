// The curve hit's one DDS conversion (hx/hand/curve_hit_messages.h): what the
// scene sends is what the lookup reads, through real CDR serialization.
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <random>

#include "hx/hand/curve_hit_messages.h"
#include "hx/scenePubSubTypes.h"

namespace hx::hand {
namespace {

hx::CurveHits through_cdr(const hx::CurveHits& in) {
  hx::CurveHitsPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(const_cast<hx::CurveHits*>(&in))());
  EXPECT_TRUE(type.serialize(const_cast<hx::CurveHits*>(&in), &payload));
  hx::CurveHits out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

TEST(CurveHitMessages, RandomHitsRoundTripThroughCdr) {
  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> u(-1.0, 1.0), f01(0.0, 1.0);
  constexpr int kVertices = 128;
  for (int trial = 0; trial < 2000; ++trial) {
    std::array<CurveHit, kFingerCount> sent{};
    hx::CurveHits message;
    for (std::size_t f = 0; f < sent.size(); ++f) {
      CurveHit& h = sent[f];
      h.hit = rng() % 4 != 0;
      if (h.hit) {
        h.segment = static_cast<int>(rng() % (kVertices - 1));
        h.fraction = f01(rng);
        h.point_world = {u(rng), u(rng), u(rng)};
        h.normal_world = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
        h.material_id = static_cast<int>(rng() % 7);
        h.collider_id = static_cast<int>(rng() % 1000);
      }
      to_message(h, message.fingers()[f]);
    }
    const hx::CurveHits received = through_cdr(message);
    for (std::size_t f = 0; f < sent.size(); ++f) {
      const CurveHit back = from_message(received.fingers()[f], kVertices);
      const CurveHit& h = sent[f];
      ASSERT_EQ(back.hit, h.hit) << "trial " << trial;
      if (!h.hit) {
        EXPECT_EQ(back.segment, -1);
        continue;
      }
      EXPECT_EQ(back.segment, h.segment);
      EXPECT_EQ(back.fraction, h.fraction);
      EXPECT_EQ(back.point_world, h.point_world);
      EXPECT_EQ(back.normal_world, h.normal_world);
      EXPECT_EQ(back.material_id, h.material_id);
      EXPECT_EQ(back.collider_id, h.collider_id);
    }
  }
}

TEST(CurveHitMessages, AMissGoesOutAsZerosAndASegmentPastTheCurveIsAMiss) {
  CurveHit miss;  // default: no hit, segment -1
  miss.point_world = {1, 2, 3};
  hx::CurveHit out;
  to_message(miss, out);
  EXPECT_FALSE(out.hit());
  EXPECT_EQ(out.segment(), 0u);
  EXPECT_EQ(out.point().x(), 0.0);
  // A hit whose segment is not on the receiver's curve (tables of another size).
  hx::CurveHit far;
  far.hit(true);
  far.segment(127);
  far.fraction(1.5);
  EXPECT_FALSE(from_message(far, 128).hit);  // segment 127 joins vertices 127 and 128: past a 128-vertex curve
  far.segment(126);
  const CurveHit near = from_message(far, 128);
  EXPECT_TRUE(near.hit);
  EXPECT_EQ(near.fraction, 1.0);  // clamped
}

}  // namespace
}  // namespace hx::hand
