#pragma once
// Comparing a component's outputs with a recording's (`hx replay --compare`),
// DDS-free: each output is matched to the recorded output that answers the
// same input, by the seq the output echoes (CableCommand.cable_state_seq,
// GloveCommand.glove_state_seq, ...), and compared field by field, each
// numeric field within a tolerance (docs/recording.md, "Replay into a
// component").
//
//   OutputComparison c(types, "hx/cable/{platform}/command", "hx::CableCommand", {});
//   c.add_recorded(bytes);   // every recorded output, first
//   c.add_replayed(bytes);   // every output of the component under test
//   c.matched(), c.worst(), c.first_mismatch()
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "hx/cdr_decoder.h"

namespace hx::recorder {

/// One leaf of a decoded sample: "tension_n[3]", "grasp_stop.active".
struct Leaf {
  std::string path;
  bool numeric = true;  ///< numbers and booleans (as 0/1); otherwise text
  bool real = false;    ///< a float or double (compared within a tolerance by default)
  double number = 0.0;
  std::string text;
};
std::vector<Leaf> flatten(const Value& value);

/// How a field is compared: `pattern` is an fnmatch pattern on the leaf
/// path ("tension_n[*]", "header.*"). A field any ignore rule matches is
/// not compared; otherwise the last tolerance rule that matches applies.
struct ToleranceRule {
  std::string pattern;
  double tolerance = 0.0;  ///< absolute; exact (0) for integers and booleans by default
  bool ignore = false;
};
/// "tension_n*=1e-6" or "wrench_fresh=ignore". Throws std::invalid_argument
/// naming the text.
ToleranceRule parse_tolerance_rule(const std::string& text);

/// What an output of `type` echoes and the rules it is compared by unless told
/// otherwise (what it echoes is the topic registry's hx::SeqEcho,
/// hx/core/topic_registry.h): header.* ignored (the component's own seq, clock and name), reals
/// within 1e-9, integers, booleans and text exact, plus what the type's own
/// bookkeeping makes differ in a replay (docs/recording.md). nullopt when
/// the type echoes no input (it cannot be matched).
struct OutputContract {
  std::string echo_field;  ///< "cable_state_seq"
  std::string echoed_topic;  ///< the input whose header.seq it echoes
  std::size_t echo_word = 0;  ///< hx::SeqEcho::word_after_header (read_echo_seq())
  std::vector<ToleranceRule> rules;
};
std::optional<OutputContract> output_contract(const std::string& type_name);

/// A mismatch or the worst difference of a field.
struct FieldDifference {
  std::string path;
  double difference = 0.0;  ///< |recorded - replayed|; +inf when text or presence differ
  double tolerance = 0.0;
  std::string recorded;
  std::string replayed;
  uint64_t echo = 0;  ///< the input seq of the output where it was seen
};

class OutputComparison {
 public:
  /// Throws std::invalid_argument when `type_name` echoes no input.
  OutputComparison(const IdlTypes& types, std::string topic, std::string type_name,
                   const std::vector<ToleranceRule>& extra_rules);

  /// A recorded output (CDR with encapsulation). A later one echoing the same
  /// input replaces the earlier (counted in recorded_repeats()): an input's
  /// last answer is the one compared. A lookup whose hits came after its
  /// answer timeout first published the safe command for the frame, then the
  /// command from those hits; the first depends on timing, the last on the input.
  void add_recorded(const uint8_t* data, std::size_t size);
  /// An output of the component under test; its last answer to an input is the
  /// one compared, as for the recording (counted in replayed_repeats()). Returns
  /// false when this output is past the tolerance.
  bool add_replayed(const uint8_t* data, std::size_t size);
  /// Leaves the output for input `echo` out of the comparison (warm-up: a
  /// component started on a window of a recording lacks the history the
  /// original had). Counted in warmup().
  void exclude(uint64_t echo) {
    if (recorded_.count(echo) && excluded_.insert(echo).second) ++warmup_;
    evaluated_ = false;
  }
  uint64_t warmup() const { return warmup_; }
  /// Leaves out every recorded output whose input is not in `inputs` (the
  /// recording does not hold it, e.g. it was sent before the recorder
  /// matched the writer): it cannot be reproduced. Counted in input_missing().
  void exclude_unless_input_in(const std::set<uint64_t>& inputs) {
    for (const auto& [echo, leaves] : recorded_)
      if (!inputs.count(echo) && excluded_.insert(echo).second) ++input_missing_;
    evaluated_ = false;
  }
  uint64_t input_missing() const { return input_missing_; }
  /// True when a recorded output echoes input `echo` (and its field `field`, for guiding).
  bool has_recorded(uint64_t echo) const { return recorded_.count(echo) != 0; }
  /// A numeric field of the recorded output for input `echo` (e.g. "wrench_seq").
  std::optional<double> recorded_field(uint64_t echo, const std::string& path) const;
  /// Whether the replayed output for input `echo` has been seen.
  bool has_replayed(uint64_t echo) const { return replayed_.count(echo) != 0; }
  /// The header.seq the component gave its output for input `echo` (0: none yet).
  uint64_t replayed_header_seq(uint64_t echo) const {
    auto it = replayed_.find(echo);
    return it == replayed_.end() ? 0 : it->second.header_seq;
  }

  const std::string& topic() const { return topic_; }
  const std::string& echo_field() const { return contract_.echo_field; }
  /// To compare (the warm-up and the outputs of missing inputs not included).
  uint64_t recorded() const { return recorded_.size() - warmup_ - input_missing_; }
  uint64_t recorded_repeats() const { return recorded_repeats_; }
  uint64_t matched() const {
    evaluate();
    return matched_;
  }
  /// Inputs whose (last) output has a field past its tolerance.
  uint64_t mismatched() const {
    evaluate();
    return mismatched_;
  }
  uint64_t unrecorded() const { return unrecorded_; }  ///< replayed outputs with no recorded counterpart
  uint64_t replayed_repeats() const { return replayed_repeats_; }
  uint64_t undecodable() const { return undecodable_; }
  /// Recorded outputs the component did not answer.
  uint64_t unanswered() const { return recorded() - matched() - mismatched(); }
  /// The first input (lowest seq) whose recorded output the component did not answer; 0 when none.
  uint64_t first_unanswered() const {
    for (const auto& [echo, leaves] : recorded_)
      if (!replayed_.count(echo) && !excluded_.count(echo)) return echo;
    return 0;
  }
  /// The worst difference of each compared field, by path.
  const std::map<std::string, FieldDifference>& worst() const {
    evaluate();
    return worst_;
  }
  /// The output past the tolerance for the lowest input seq (its first field past it).
  const std::optional<FieldDifference>& first_mismatch() const {
    evaluate();
    return first_mismatch_;
  }

 private:
  struct Replayed {
    uint64_t header_seq = 0;
    std::vector<Leaf> leaves;
  };
  const ToleranceRule* rule_for(const std::string& path) const;
  /// nullopt (counted in undecodable()) when the bytes are not a sample of the type.
  std::optional<Value> decode(const uint8_t* data, std::size_t size);
  /// Field by field; the worst differences and the first field past its tolerance into the given.
  bool compare(const std::vector<Leaf>& recorded, const std::vector<Leaf>& replayed, uint64_t echo,
               std::map<std::string, FieldDifference>* worst, std::optional<FieldDifference>* first) const;
  /// The counts, worst differences and first mismatch from each input's last answers.
  void evaluate() const;

  const IdlTypes& types_;
  std::string topic_, type_;
  OutputContract contract_;
  std::map<uint64_t, std::vector<Leaf>> recorded_;
  std::map<uint64_t, Replayed> replayed_;  // by input seq: the component's last answer
  std::set<uint64_t> excluded_;
  uint64_t warmup_ = 0, input_missing_ = 0;
  uint64_t recorded_repeats_ = 0, unrecorded_ = 0, replayed_repeats_ = 0, undecodable_ = 0;
  mutable bool evaluated_ = false;
  mutable uint64_t matched_ = 0, mismatched_ = 0;
  mutable std::map<std::string, FieldDifference> worst_;
  mutable std::optional<FieldDifference> first_mismatch_;
};

}  // namespace hx::recorder
