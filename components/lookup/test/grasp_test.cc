// hx/lookup/grasp.h: a grasp is the thumb and another finger at their stops
// on one moving object; it begins within the engage tolerance and ends past
// the release tolerance.
#include "hx/lookup/grasp.h"

#include <gtest/gtest.h>

namespace hx::lookup {
namespace {

FingerStops stops_on(int object, double target, std::array<bool, 5> on) {
  FingerStops s;
  for (std::size_t f = 0; f < 5; ++f) {
    s.object[f] = on[f] ? object : -1;
    s.target_bend[f] = target;
  }
  return s;
}

TEST(GraspDetector, TheThumbAndAnotherFingerAtTheirStopsHoldTheObject) {
  GraspDetector d;
  const FingerStops stops = stops_on(3, 0.4, {true, true, false, false, false});
  // Still closing: 0.02 short of the stops (beyond the engage tolerance 0.01).
  GraspReading r = d.read({0.38, 0.38, 0.5, 0.5, 0.5}, stops);
  EXPECT_EQ(r.held_object, -1);
  EXPECT_FALSE(r.at_stop[0]);
  EXPECT_EQ(r.finger_objects[0], 3);
  EXPECT_EQ(r.finger_objects[2], -1);
  r = d.read({0.395, 0.4, 0.5, 0.5, 0.5}, stops);
  EXPECT_EQ(r.held_object, 3);
  EXPECT_TRUE(r.at_stop[0]);
  EXPECT_TRUE(r.at_stop[1]);
  EXPECT_FALSE(r.at_stop[2]) << "a finger without a stop on the object is not at one";
  // Held: a stop moved 0.03 away (the object moved in the hand) keeps the grasp.
  FingerStops moved = stops;
  moved.target_bend[0] = 0.43;
  EXPECT_EQ(d.read({0.4, 0.4, 0.5, 0.5, 0.5}, moved).held_object, 3);
  // Opening: 0.06 from the stops ends it.
  EXPECT_EQ(d.read({0.37, 0.34, 0.3, 0.3, 0.3}, moved).held_object, -1);
  // And it begins again only within the engage tolerance.
  EXPECT_EQ(d.read({0.41, 0.4, 0.5, 0.5, 0.5}, moved).held_object, -1);
  EXPECT_EQ(d.read({0.425, 0.4, 0.5, 0.5, 0.5}, moved).held_object, 3);
}

TEST(GraspDetector, NoOppositionNoGrasp) {
  GraspDetector d;
  // Four fingers on the object without the thumb: a touch, not a grasp.
  EXPECT_EQ(d.read({0.0, 0.4, 0.4, 0.4, 0.4}, stops_on(1, 0.4, {false, true, true, true, true})).held_object, -1);
  // The thumb alone.
  EXPECT_EQ(d.read({0.4, 0.0, 0.0, 0.0, 0.0}, stops_on(1, 0.4, {true, false, false, false, false})).held_object, -1);
  // The thumb on one object, the index on another.
  FingerStops two = stops_on(1, 0.4, {true, true, false, false, false});
  two.object[1] = 2;
  EXPECT_EQ(d.read({0.4, 0.4, 0.0, 0.0, 0.0}, two).held_object, -1);
  // The thumb and the little finger do hold.
  EXPECT_EQ(d.read({0.4, 0.0, 0.0, 0.0, 0.4}, stops_on(5, 0.4, {true, false, false, false, true})).held_object, 5);
}

}  // namespace
}  // namespace hx::lookup
