// The topic registry without C++ types (for the CLI, the recorder, the replay
// and docs): every topic of the contract, its type name, QoS profile, writer,
// and which input its samples answer. No DDS header: DDS-free libraries (the
// recorder's comparison) read it too. The typed TopicSpecs are in
// hx/core/topics.h.
//
//
// Devices are instances (docs/architecture.md, "Devices are instances"). A
// topic that serves one device is a pattern with the device's name as its
// third path segment: hx/glove/{glove}/state is hx/glove/left/state for the
// glove named "left". The world-wide topics (the scene's info, the frames,
// diagnostics, the view, replay) have no placeholder.
//
//   const TopicInfo* t = find_topic("hx/cable/a/command");  // the pattern hx/cable/{platform}/command
//   t->answers.input_topic  // "hx/cable/{platform}/state": a command answers a cable state,
//   t->answers.field        // by its cable_state_seq
//   answered_topic(*t, "hx/cable/a/command")  // "hx/cable/a/state"
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace hx {

/// The instance names of the devices a component serves: its glove and its
/// platform. Unset names take the defaults, so a lab of one glove and one
/// platform names neither.
struct DeviceNames {
  static constexpr std::string_view kDefaultGlove = "right";
  static constexpr std::string_view kDefaultPlatform = "a";
  std::string glove{kDefaultGlove};
  std::string platform{kDefaultPlatform};
};

/// Empty when `name` may name a device (1 to 20 of a-z, 0-9 and _, starting
/// with a letter), else why not.
std::string device_name_error(std::string_view name);
/// Whether `name` is a pattern (has a {glove} or {platform} placeholder).
bool is_topic_pattern(std::string_view name);
/// `pattern` with {glove} and {platform} replaced by the devices' names.
std::string topic_for(std::string_view pattern, const DeviceNames& devices);
/// Whether `name` is an instance of `pattern` (each placeholder one path
/// segment that is a valid device name); fills `devices` with what it names.
bool topic_matches(std::string_view pattern, std::string_view name, DeviceNames* devices = nullptr);

/// Which input a topic's samples answer, and by which field: the answer
/// carries the input sample's header.seq (docs/architecture.md, "Answers
/// name what they answer"). The field is an unsigned long long among the
/// 8-byte fields that directly follow the SampleHeader, `word_after_header`
/// of them (0: the first), so it is found in the CDR bytes without
/// decoding: recorder::read_echo_seq(). recording_test checks each entry
/// against fastddsgen's serialization.
struct SeqEcho {
  std::string_view input_topic;       ///< empty: the topic answers no input
  std::string_view field;             ///< "cable_state_seq"
  std::size_t word_after_header = 0;  ///< its place among the 8-byte fields after the header
  bool answers_an_input() const { return !input_topic.empty(); }
};

/// A registry entry without its C++ type.
struct TopicInfo {
  std::string_view name;
  std::string_view type_name;    // as on the wire: "hx::CableState"
  std::string_view qos_profile;
  std::string_view writers;      // which component writes it
  std::string_view summary;      // one line
  SeqEcho answers = {};          // the input it answers (CableCommand: hx/cable/{platform}/state by cable_state_seq)
};

/// Every topic of the contract, in the order of README.md's table.
const std::vector<TopicInfo>& topic_registry();
/// The entry of `name` (a topic, or a pattern of the registry), or nullptr
/// for a topic outside the contract.
const TopicInfo* find_topic(std::string_view name);
/// The topic that `name`'s samples answer: `info.answers.input_topic` for
/// the devices `name` names ("hx/cable/a/command" -> "hx/cable/a/state");
/// empty when it answers none.
std::string answered_topic(const TopicInfo& info, std::string_view name);
/// The entry of the first topic of type `type_name` ("hx::CableCommand", a
/// leading "::" ignored) that answers an input, or nullptr when no topic of
/// that type answers one.
const TopicInfo* find_answering_type(std::string_view type_name);

}  // namespace hx
