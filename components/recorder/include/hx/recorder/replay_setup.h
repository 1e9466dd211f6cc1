#pragma once
// What `hx replay` sends and compares, decided from the file before anything
// is sent (docs/recording.md):
//
//   ReplayPlan plan = plan_replay(reader, summary, selection, std::cerr);
//   std::unique_ptr<ComparisonSetup> comparison = set_up_comparison(reader, summary, plan, selection);
//
// plan_replay() picks the channels (--topics / --inputs-of / --exclude, the
// compared outputs never) and the span (--start / --end); set_up_comparison()
// loads the recorded outputs of --compare, by the input seq they echo, and
// finds the input they answer (the trigger) and, in --lockstep, the input the
// component's answers name (GuidedInput, hx/recorder/lockstep.h). A refusal
// throws ReplaySetupError with the message and exit code hx replay gives.
#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hx/cdr_decoder.h"
#include "hx/recorder/compare.h"
#include "hx/recorder/mcap_reader.h"
#include "hx/recorder/recording.h"

namespace hx::recorder {

/// A replay refused before anything is sent: 2 for options that contradict
/// each other or the file, 1 for a file with nothing to replay.
class ReplaySetupError : public std::runtime_error {
 public:
  ReplaySetupError(int exit_code, const std::string& message) : std::runtime_error(message), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

/// The options of hx replay that choose what is sent and compared.
struct ReplaySelection {
  std::string file;                      ///< for messages
  std::vector<std::string> topics;       ///< names or globs; empty: all
  std::vector<std::string> exclude;
  std::string inputs_of;                 ///< a component: what its role reads (components/core/src/topics.cc)
  std::string glove, platform;           ///< --inputs-of the component of these devices (empty: every instance)
  std::vector<std::string> compare;      ///< outputs of the component under test
  std::vector<std::string> tolerances;   ///< "FIELD=VALUE" / "FIELD=ignore"
  double start_s = 0.0;
  double end_s = -1.0;  ///< < 0: to the end
  bool loop = false;
  bool lockstep = false;
  bool from_first_answer = false;
};

/// The channels to replay and the span of the recording they cover.
struct ReplayPlan {
  std::vector<WriterDescription> writers;  ///< by channel id (only those replayed are set)
  std::vector<bool> replayed;              ///< by channel id (65536)
  std::size_t channel_count = 0;
  uint64_t first_ns = 0, last_ns = 0;          ///< log times of the replayed channels
  uint64_t start_log_ns = 0, end_log_ns = 0;   ///< --start, --end
  uint64_t total_messages = 0;
  double fastest_period_s = 0.0;  ///< the fastest replayed topic's mean period (a "period" step); 0: unknown

  bool replays(uint16_t channel_id) const { return channel_id < replayed.size() && replayed[channel_id]; }
  /// The replayed channels' topics, by channel id.
  std::vector<std::string> topics() const;
};

/// "tension_solver" for "hx_tension_solver" or "tension_solver".
std::string node_role_name(std::string node);

/// Throws ReplaySetupError; notes (a channel skipped, a type from the schema)
/// go to `log` as "hx replay: ..." lines.
ReplayPlan plan_replay(McapReader& reader, const McapSummary& summary, const ReplaySelection& selection,
                       std::ostream& log);

struct GuidedInput;

/// The recorded outputs of --compare and what they answer.
struct ComparisonSetup {
  std::shared_ptr<const IdlTypes> types;
  std::vector<std::unique_ptr<OutputComparison>> comparisons;  ///< by --compare topic
  std::vector<std::string> types_by_comparison;                ///< their DDS types (for the readers)
  std::string trigger;                 ///< the input the outputs answer (header.seq they echo)
  /// --lockstep: the input held back, if the component has one, named for
  /// the instance compared (hx/cable/a/wrench_request).
  std::shared_ptr<const GuidedInput> guided;
  OutputComparison* guide = nullptr;   ///< the compared output that names it
  OutputComparison* ack = nullptr;     ///< the compared output it answers
};

/// nullptr without --compare. Throws ReplaySetupError.
std::unique_ptr<ComparisonSetup> set_up_comparison(McapReader& reader, const McapSummary& summary,
                                                   const ReplayPlan& plan, const ReplaySelection& selection);

}  // namespace hx::recorder
