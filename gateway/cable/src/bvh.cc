#include "hx/cable_gateway/bvh.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hx::cable_gateway {

namespace {

struct Token {
  std::string text;
  int line = 0;
};

/// Splits BVH text into whitespace-separated tokens, remembering their line.
/// A ':' ends a token and is kept with it ("Frames:" "Time:").
std::vector<Token> tokenize(const std::string& text) {
  std::vector<Token> tokens;
  int line = 1;
  std::string current;
  int current_line = 1;
  auto flush = [&] {
    if (!current.empty()) tokens.push_back({current, current_line});
    current.clear();
  };
  for (char c : text) {
    if (c == '\n') {
      flush();
      ++line;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      flush();
    } else if (c == '{' || c == '}') {
      flush();
      tokens.push_back({std::string(1, c), line});
    } else {
      if (current.empty()) current_line = line;
      current.push_back(c);
      if (c == ':') flush();
    }
  }
  flush();
  return tokens;
}

class Parser {
 public:
  Parser(std::vector<Token> tokens, std::string name) : tokens_(std::move(tokens)), name_(std::move(name)) {}

  BvhClip parse() {
    expect("HIERARCHY");
    BvhClip clip;
    expect("ROOT");
    parse_joint(clip, -1, false);
    if (clip.channel_count == 0) fail(peek_line(), "the skeleton declares no channels");
    expect("MOTION");
    expect("Frames:");
    clip.frame_count = parse_int();
    if (clip.frame_count <= 0) fail(last_line_, "Frames must be positive, got " + std::to_string(clip.frame_count));
    expect("Frame");
    expect("Time:");
    clip.frame_time_s = parse_double();
    if (!(clip.frame_time_s > 0.0)) fail(last_line_, "Frame Time must be positive, got " + tokens_[pos_ - 1].text);
    const std::size_t value_count = static_cast<std::size_t>(clip.frame_count) * clip.channel_count;
    clip.motion.reserve(value_count);
    for (int frame = 0; frame < clip.frame_count; ++frame) {
      if (at_end()) {
        fail(last_line_, "expected " + std::to_string(clip.frame_count) + " frames, found " + std::to_string(frame));
      }
      const int line = tokens_[pos_].line;
      for (int c = 0; c < clip.channel_count; ++c) {
        if (at_end() || tokens_[pos_].line != line) {
          fail(line, "frame " + std::to_string(frame) + " has " + std::to_string(c) + " values, expected " +
                         std::to_string(clip.channel_count));
        }
        clip.motion.push_back(parse_double());
      }
      if (!at_end() && tokens_[pos_].line == line) {
        fail(line, "frame " + std::to_string(frame) + " has more than " + std::to_string(clip.channel_count) +
                       " values");
      }
    }
    if (!at_end()) fail(tokens_[pos_].line, "unexpected data after the last frame: '" + tokens_[pos_].text + "'");
    return clip;
  }

 private:
  bool at_end() const { return pos_ >= tokens_.size(); }
  int peek_line() const { return at_end() ? last_line_ : tokens_[pos_].line; }

  [[noreturn]] void fail(int line, const std::string& message) const {
    throw std::runtime_error(name_ + ":" + std::to_string(line) + ": " + message);
  }

  const Token& next(const char* what) {
    if (at_end()) fail(last_line_, std::string("unexpected end of file, expected ") + what);
    last_line_ = tokens_[pos_].line;
    return tokens_[pos_++];
  }

  void expect(const char* word) {
    const Token& t = next(word);
    if (t.text != word) fail(t.line, std::string("expected '") + word + "', got '" + t.text + "'");
  }

  double parse_double() {
    const Token& t = next("a number");
    errno = 0;
    char* end = nullptr;
    const double value = std::strtod(t.text.c_str(), &end);
    if (end == t.text.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
      fail(t.line, "expected a finite number, got '" + t.text + "'");
    }
    return value;
  }

  int parse_int() {
    const Token& t = next("an integer");
    char* end = nullptr;
    const long value = std::strtol(t.text.c_str(), &end, 10);
    if (end == t.text.c_str() || *end != '\0') fail(t.line, "expected an integer, got '" + t.text + "'");
    return static_cast<int>(value);
  }

  BvhChannel parse_channel() {
    const Token& t = next("a channel name");
    if (t.text == "Xposition") return BvhChannel::x_position;
    if (t.text == "Yposition") return BvhChannel::y_position;
    if (t.text == "Zposition") return BvhChannel::z_position;
    if (t.text == "Xrotation") return BvhChannel::x_rotation;
    if (t.text == "Yrotation") return BvhChannel::y_rotation;
    if (t.text == "Zrotation") return BvhChannel::z_rotation;
    fail(t.line, "unknown channel '" + t.text + "'");
  }

  Eigen::Vector3d parse_offset() {
    expect("OFFSET");
    Eigen::Vector3d offset;
    for (int i = 0; i < 3; ++i) offset[i] = parse_double();
    return offset;
  }

  /// After ROOT/JOINT (is_end_site false) or "End Site" (true).
  void parse_joint(BvhClip& clip, int parent, bool is_end_site) {
    BvhJoint joint;
    joint.parent = parent;
    joint.is_end_site = is_end_site;
    if (is_end_site) {
      joint.name = clip.joints[parent].name + "_end";
    } else {
      const Token& name = next("a joint name");
      if (name.text == "{") fail(name.line, "joint without a name");
      joint.name = name.text;
    }
    expect("{");
    joint.offset = parse_offset();
    if (!is_end_site) {
      expect("CHANNELS");
      const int line = last_line_;
      const int count = parse_int();
      if (count < 0 || count > 6) fail(line, "CHANNELS count must be 0..6, got " + std::to_string(count));
      for (int i = 0; i < count; ++i) joint.channels.push_back(parse_channel());
    }
    joint.first_channel = clip.channel_count;
    clip.channel_count += static_cast<int>(joint.channels.size());
    const int index = static_cast<int>(clip.joints.size());
    clip.joints.push_back(std::move(joint));
    while (true) {
      const Token& t = next("JOINT, End Site or '}'");
      if (t.text == "}") return;
      if (is_end_site) fail(t.line, "an End Site cannot have children, got '" + t.text + "'");
      if (t.text == "JOINT") {
        parse_joint(clip, index, false);
      } else if (t.text == "End") {
        expect("Site");
        parse_joint(clip, index, true);
      } else {
        fail(t.line, "expected JOINT, End Site or '}', got '" + t.text + "'");
      }
    }
  }

  std::vector<Token> tokens_;
  std::string name_;
  std::size_t pos_ = 0;
  int last_line_ = 1;
};

}  // namespace

int BvhClip::find_joint(const std::string& name) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

BvhClip parse_bvh(const std::string& text, const std::string& name) {
  return Parser(tokenize(text), name).parse();
}

BvhClip load_bvh_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open BVH file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parse_bvh(buffer.str(), path);
}

Eigen::Matrix3d channel_rotation(const BvhJoint& joint, const double* frame_values) {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  constexpr double kRadPerDeg = M_PI / 180.0;
  for (std::size_t c = 0; c < joint.channels.size(); ++c) {
    const double angle_rad = frame_values[joint.first_channel + c] * kRadPerDeg;
    switch (joint.channels[c]) {
      case BvhChannel::x_rotation: rotation = rotation * Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitX()); break;
      case BvhChannel::y_rotation: rotation = rotation * Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitY()); break;
      case BvhChannel::z_rotation: rotation = rotation * Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitZ()); break;
      default: break;
    }
  }
  return rotation;
}

void forward_kinematics(const BvhClip& clip, int frame, std::vector<Eigen::Isometry3d>& world_from_joint) {
  const double* values = clip.frame(frame);
  for (std::size_t j = 0; j < clip.joints.size(); ++j) {
    const BvhJoint& joint = clip.joints[j];
    Eigen::Vector3d translation = joint.offset;
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      const double v = values[joint.first_channel + c];
      switch (joint.channels[c]) {
        case BvhChannel::x_position: translation.x() += v; break;
        case BvhChannel::y_position: translation.y() += v; break;
        case BvhChannel::z_position: translation.z() += v; break;
        default: break;
      }
    }
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    local.translation() = translation;
    local.linear() = channel_rotation(joint, values);
    world_from_joint[j] = joint.parent < 0 ? local : world_from_joint[joint.parent] * local;
  }
}

}  // namespace hx::cable_gateway
