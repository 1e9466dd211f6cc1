#include "hx/hand/hand_model.h"

#include "hx/core/config.h"

#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace hx::hand {

namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr const char* kFingerNames[kFingerCount] = {"thumb", "index", "middle", "ring", "little"};

class Fnv1a {
 public:
  void add_bytes(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      hash_ ^= bytes[i];
      hash_ *= 1099511628211ull;
    }
  }
  void add(double value) { add_bytes(&value, sizeof value); }
  void add(int value) { add_bytes(&value, sizeof value); }
  void add(const std::string& text) { add_bytes(text.data(), text.size()); add(static_cast<int>(text.size())); }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 14695981039346656037ull;
};

std::uint64_t hash_model(Side side, double hand_length_m, const std::array<FingerModel, kFingerCount>& fingers) {
  Fnv1a h;
  h.add(side == Side::right ? 1 : 2);
  h.add(hand_length_m);
  for (const FingerModel& finger : fingers) {
    h.add(finger.name);
    const Eigen::Matrix4d m = finger.wrist_from_base.matrix();
    for (int i = 0; i < 16; ++i) h.add(m.data()[i]);
    h.add(finger.first_driven);
    for (const DhJoint& j : finger.joints) {
      h.add(j.name);
      for (double v : {j.a_m, j.alpha_rad, j.d_m, j.theta_offset_rad, j.min_rad, j.max_rad,
                       j.angle_at_bend0_rad, j.angle_at_bend1_rad}) {
        h.add(v);
      }
      h.add(j.driven ? 1 : 0);
      h.add(static_cast<int>(j.sensed_input));
    }
  }
  return h.value();
}

DhJoint parse_joint(const ConfigNode& node, double hand_length_m) {
  node.expect_only_keys({"name", "sensed", "driven_deg", "a_ratio", "alpha_deg", "d_m",
                         "theta_offset_deg", "range_deg"});
  DhJoint joint;
  joint.name = node.get<std::string>("name");
  joint.a_m = node.get_in_range<double>("a_ratio", 0.0, 1.0) * hand_length_m;
  joint.alpha_rad = node.get_in_range_or<double>("alpha_deg", -180.0, 180.0, 0.0) * kDegToRad;
  joint.d_m = node.get_in_range_or<double>("d_m", -0.1, 0.1, 0.0);
  joint.theta_offset_rad = node.get_in_range_or<double>("theta_offset_deg", -180.0, 180.0, 0.0) * kDegToRad;
  const std::vector<double> range = node.get_vector("range_deg", 2);
  if (!(range[0] < range[1])) node.child("range_deg").fail("range must be [min, max] with min < max");
  joint.min_rad = range[0] * kDegToRad;
  joint.max_rad = range[1] * kDegToRad;
  const bool has_sensed = node.has("sensed");
  const bool has_driven = node.has("driven_deg");
  if (has_sensed == has_driven) node.fail("a joint needs exactly one of 'sensed' or 'driven_deg'");
  if (has_driven) {
    joint.driven = true;
    const std::vector<double> driven = node.get_vector("driven_deg", 2);
    for (double q : driven) {
      if (q < range[0] || q > range[1]) {
        std::ostringstream msg;
        msg << "driven angle " << q << " deg is outside the joint range [" << range[0] << ", " << range[1] << "]";
        node.child("driven_deg").fail(msg.str());
      }
    }
    joint.angle_at_bend0_rad = driven[0] * kDegToRad;
    joint.angle_at_bend1_rad = driven[1] * kDegToRad;
  } else {
    const std::string input = node.get<std::string>("sensed");
    if (input == "abduction") joint.sensed_input = SensedInput::abduction;
    else if (input == "thumb_cmc_flex") joint.sensed_input = SensedInput::thumb_cmc_flex;
    else node.child("sensed").fail("expected 'abduction' or 'thumb_cmc_flex', got '" + input + "'");
  }
  return joint;
}

Eigen::Isometry3d parse_fixed_transform(const ConfigNode& node, double hand_length_m) {
  node.expect_only_keys({"xyz_ratio", "rpy_deg"});
  const std::vector<double> xyz = node.get_vector("xyz_ratio", 3);
  const std::vector<double> rpy = node.get_vector("rpy_deg", 3);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]) * hand_length_m;
  t.linear() = (Eigen::AngleAxisd(rpy[2] * kDegToRad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy[1] * kDegToRad, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy[0] * kDegToRad, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

}  // namespace

const char* finger_name(int finger) {
  if (finger < 0 || finger >= kFingerCount) return "invalid";
  return kFingerNames[finger];
}

HandModel::HandModel(Side side, double hand_length_m, std::array<FingerModel, kFingerCount> fingers)
    : side_(side), hand_length_m_(hand_length_m), fingers_(std::move(fingers)) {
  if (!(hand_length_m_ > 0.0) || !std::isfinite(hand_length_m_)) {
    throw std::invalid_argument("hand model: hand length must be positive");
  }
  for (FingerModel& finger : fingers_) {
    int first = -1;
    for (std::size_t j = 0; j < finger.joints.size(); ++j) {
      if (finger.joints[j].driven && first < 0) first = static_cast<int>(j);
      if (!finger.joints[j].driven && first >= 0) {
        throw std::invalid_argument("hand model: finger '" + finger.name + "': sensed joint '" +
                                    finger.joints[j].name + "' after a driven joint (not supported)");
      }
    }
    if (first < 0) throw std::invalid_argument("hand model: finger '" + finger.name + "' has no driven joint");
    finger.first_driven = first;
  }
  hash_ = hash_model(side_, hand_length_m_, fingers_);
}

double HandModel::finger_length_m(int f) const {
  const FingerModel& finger = this->finger(f);
  double length = 0.0;
  for (std::size_t j = static_cast<std::size_t>(finger.first_driven); j < finger.joints.size(); ++j) {
    length += finger.joints[j].a_m;
  }
  return length;
}

HandModel load_hand_model(const ConfigNode& root) {
  root.expect_only_keys({"side", "hand_length_m", "fingers"});
  const std::string side_text = root.get_or<std::string>("side", "right");
  if (side_text != "right") {
    root.child("side").fail("the model file describes a right hand ('right'); a left hand is mirrored(), got '" +
                            side_text + "'");
  }
  const double hand_length_m = root.get_in_range<double>("hand_length_m", 0.10, 0.30);
  const ConfigNode fingers_node = root.child("fingers");
  fingers_node.expect_only_keys({"thumb", "index", "middle", "ring", "little"});
  std::array<FingerModel, kFingerCount> fingers;
  for (int f = 0; f < kFingerCount; ++f) {
    const ConfigNode node = fingers_node.child(kFingerNames[f]);
    node.expect_only_keys({"wrist_from_base", "joints"});
    FingerModel& finger = fingers[static_cast<std::size_t>(f)];
    finger.name = kFingerNames[f];
    finger.wrist_from_base = parse_fixed_transform(node.child("wrist_from_base"), hand_length_m);
    const ConfigNode joints = node.child("joints");
    if (!joints.is_sequence() || joints.size() == 0) joints.fail("expected a non-empty sequence of joints");
    for (std::size_t j = 0; j < joints.size(); ++j) finger.joints.push_back(parse_joint(joints[j], hand_length_m));
    bool seen_driven = false;
    for (std::size_t j = 0; j < finger.joints.size(); ++j) {
      if (finger.joints[j].driven) seen_driven = true;
      else if (seen_driven) joints[j].fail("sensed joint after a driven joint (sensed joints must come first)");
    }
    if (!seen_driven) joints.fail("finger has no driven joint");
  }
  return HandModel(Side::right, hand_length_m, std::move(fingers));
}

HandModel load_hand_model_file(const std::string& path) { return load_hand_model(load_config(path)); }

HandModel mirrored(const HandModel& model) {
  std::array<FingerModel, kFingerCount> fingers;
  for (int f = 0; f < kFingerCount; ++f) fingers[static_cast<std::size_t>(f)] = model.finger(f);
  return HandModel(model.side() == Side::right ? Side::left : Side::right, model.hand_length_m(), std::move(fingers));
}

Eigen::Isometry3d mirror_x(const Eigen::Isometry3d& transform) {
  Eigen::Isometry3d out = transform;
  out.linear()(0, 1) = -out.linear()(0, 1);
  out.linear()(0, 2) = -out.linear()(0, 2);
  out.linear()(1, 0) = -out.linear()(1, 0);
  out.linear()(2, 0) = -out.linear()(2, 0);
  out.translation().x() = -out.translation().x();
  return out;
}

Eigen::Isometry3d dh_transform(const DhJoint& joint, double q_rad) {
  const double theta = joint.theta_offset_rad + q_rad;
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(joint.alpha_rad), sa = std::sin(joint.alpha_rad);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() << ct, -st * ca, st * sa,
                st, ct * ca, -ct * sa,
                0.0, sa, ca;
  t.translation() << joint.a_m * ct, joint.a_m * st, joint.d_m;
  return t;
}

}  // namespace hx::hand
