// The topic registry without C++ types (for the CLI, the recorder, the replay
// and docs): every topic of the contract, its type name, QoS profile, writer,
// and which input its samples answer. No DDS header: DDS-free libraries (the
// recorder's comparison) read it too. The typed TopicSpecs are in
// hx/core/topics.h.
//
//   const TopicInfo* t = find_topic("hx/cable/command");
//   t->answers.input_topic  // "hx/cable/state": a command answers a cable state,
//   t->answers.field        // by its cable_state_seq
#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

namespace hx {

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
  SeqEcho answers = {};          // the input it answers (CableCommand: hx/cable/state by cable_state_seq)
};

/// Every topic of the contract, in the order of README.md's table.
const std::vector<TopicInfo>& topic_registry();
/// The entry of `name`, or nullptr for a topic outside the contract.
const TopicInfo* find_topic(std::string_view name);
/// The entry of the first topic of type `type_name` ("hx::CableCommand", a
/// leading "::" ignored) that answers an input, or nullptr when no topic of
/// that type answers one.
const TopicInfo* find_answering_type(std::string_view type_name);

}  // namespace hx
