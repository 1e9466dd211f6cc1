// Which of hx_world's moving objects the glove holds (hx/lookup/{glove}/grasp,
// docs/scene.md "Grasp"): read from each glove state against the commands
// in effect. A finger is at its stop on object o when the command it obeys
// came from a curve hit on o (CurveHit.object_index) and its bend has
// reached that command's target, within a tolerance: the admittance glove
// holds a finger at its target while the wearer closes against it (seed 000,
// section V), so a closing finger sits at the stop, and an opening one
// leaves it. The hand holds o when the thumb and at least one other finger
// are at their stops on o (opposition: a grasp, not a touch). Hysteresis:
// a grasp begins within `engage_tolerance` of the stops and holds until
// the fingers are more than `release_tolerance` from them, so the stops'
// small moves as the object moves in the hand (a new target a few
// thousandths of bend away, reached within a few milliseconds) do not drop it.
// Pure, no allocation.
#pragma once

#include <array>

namespace hx::lookup {

struct GraspOptions {
  double engage_tolerance = 0.01;   // bend (0..1): at the stop, to begin a grasp
  double release_tolerance = 0.05;  // bend: farther than this from the stops ends it
};

/// The command each finger obeys: the moving object its stop is on (-1:
/// none, the static scene, or not engaged) and its target bend.
struct FingerStops {
  std::array<int, 5> object{-1, -1, -1, -1, -1};
  std::array<double, 5> target_bend{};
};

struct GraspReading {
  int held_object = -1;
  std::array<int, 5> finger_objects{-1, -1, -1, -1, -1};
  std::array<bool, 5> at_stop{};
};

class GraspDetector {
 public:
  explicit GraspDetector(const GraspOptions& options = {}) : options_(options) {}
  /// One glove state's bends (thumb first) against the stops in effect.
  GraspReading read(const std::array<double, 5>& bend, const FingerStops& stops) {
    GraspReading r;
    r.finger_objects = stops.object;
    for (std::size_t f = 0; f < 5; ++f) {
      const double tolerance = stops.object[f] >= 0 && stops.object[f] == held_ ? options_.release_tolerance
                                                                                   : options_.engage_tolerance;
      r.at_stop[f] = stops.object[f] >= 0 && bend[f] >= stops.target_bend[f] - tolerance;
    }
    const int thumb_object = r.at_stop[0] ? stops.object[0] : -1;
    bool opposed = false;
    for (std::size_t f = 1; f < 5; ++f) opposed |= r.at_stop[f] && stops.object[f] == thumb_object;
    held_ = thumb_object >= 0 && opposed ? thumb_object : -1;
    r.held_object = held_;
    return r;
  }
  int held_object() const { return held_; }

 private:
  GraspOptions options_;
  int held_ = -1;
};

}  // namespace hx::lookup
