// Comparing a component's outputs with a recording's: see compare.h.
#include "hx/recorder/compare.h"

#include <fnmatch.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "hx/core/topic_registry.h"

namespace hx::recorder {

namespace {

void flatten_into(const Value& v, const std::string& path, std::vector<Leaf>& out) {
  switch (v.kind) {
    case Value::Kind::kStruct:
      for (const auto& [name, field] : v.fields) flatten_into(field, path.empty() ? name : path + "." + name, out);
      return;
    case Value::Kind::kList:
      for (std::size_t i = 0; i < v.items.size(); ++i) flatten_into(v.items[i], path + "[" + std::to_string(i) + "]", out);
      return;
    case Value::Kind::kInteger:
      out.push_back({path, true, false, static_cast<double>(v.integer), std::to_string(v.integer)});
      return;
    case Value::Kind::kUnsigned:
      out.push_back({path, true, false, static_cast<double>(v.unsigned_integer), std::to_string(v.unsigned_integer)});
      return;
    case Value::Kind::kBoolean:
      out.push_back({path, true, false, v.boolean ? 1.0 : 0.0, v.boolean ? "true" : "false"});
      return;
    case Value::Kind::kReal: {
      char text[40];
      std::snprintf(text, sizeof(text), "%.17g", v.real);
      out.push_back({path, true, true, v.real, text});
      return;
    }
    case Value::Kind::kString:
      out.push_back({path, false, false, 0.0, v.text});
      return;
  }
}

}  // namespace

std::vector<Leaf> flatten(const Value& value) {
  std::vector<Leaf> out;
  flatten_into(value, "", out);
  return out;
}

ToleranceRule parse_tolerance_rule(const std::string& text) {
  const auto eq = text.rfind('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw std::invalid_argument("tolerance '" + text + "': expected FIELD=VALUE or FIELD=ignore (e.g. tension_n*=1e-6)");
  ToleranceRule rule;
  rule.pattern = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  if (value == "ignore") {
    rule.ignore = true;
    return rule;
  }
  char* end = nullptr;
  rule.tolerance = std::strtod(value.c_str(), &end);
  if (end == value.c_str() || *end != '\0' || !std::isfinite(rule.tolerance) || rule.tolerance < 0)
    throw std::invalid_argument("tolerance '" + text + "': '" + value + "' is not a finite number >= 0 or 'ignore'");
  return rule;
}

std::optional<OutputContract> output_contract(const std::string& type_name) {
  // What it answers, from the registry (hx/core/topic_registry.h).
  const TopicInfo* answering = find_answering_type(type_name);
  if (!answering) return std::nullopt;
  const std::string type(answering->type_name);
  OutputContract c;
  c.echo_field = std::string(answering->answers.field);
  c.echoed_topic = std::string(answering->answers.input_topic);
  c.echo_word = answering->answers.word_after_header;
  // What the type's own bookkeeping makes differ in a replay.
  if (type == "hx::CableCommand") {
    // Whether the wrench answered this very state's effector: the replayed
    // environment's requests echo the original solver's effector seqs.
    c.rules.push_back({"wrench_fresh", 0.0, true});
  } else if (type == "hx::GloveCommand") {
    // The component's own frame numbering and clock.
    c.rules.push_back({"frame_seq", 0.0, true});
    c.rules.push_back({"frame_stamp_ns", 0.0, true});
  } else if (type == "hx::CurveHits") {
    c.rules.push_back({"frame_stamp_ns", 0.0, true});
    c.rules.push_back({"query_ns", 0.0, true});  // time spent in the query
  }
  c.rules.insert(c.rules.begin(), {"header.*", 0.0, true});
  return c;
}

OutputComparison::OutputComparison(const IdlTypes& types, std::string topic, std::string type_name,
                                   const std::vector<ToleranceRule>& extra_rules)
    : types_(types), topic_(std::move(topic)), type_(std::move(type_name)) {
  auto contract = output_contract(type_);
  if (!contract)
    throw std::invalid_argument(topic_ + " (" + type_ +
                                ") echoes no input seq: its outputs cannot be matched to the recorded ones "
                                "(comparable: CableCommand, EffectorState, GloveCommand, CurveFrames, CurveHits, "
                                "WrenchRequest)");
  contract_ = *contract;
  contract_.rules.insert(contract_.rules.end(), extra_rules.begin(), extra_rules.end());
  if (type_.rfind("::", 0) == 0) type_ = type_.substr(2);
}

const ToleranceRule* OutputComparison::rule_for(const std::string& path) const {
  // Any ignore rule that matches wins (a broad "*=1e-6" does not bring the
  // header back); otherwise the last tolerance rule that matches.
  const ToleranceRule* found = nullptr;
  for (const ToleranceRule& r : contract_.rules) {
    if (fnmatch(r.pattern.c_str(), path.c_str(), 0) != 0) continue;
    if (r.ignore) return &r;
    found = &r;
  }
  return found;
}

std::optional<Value> OutputComparison::decode(const uint8_t* data, std::size_t size) {
  try {
    return types_.decode(type_, data, size);
  } catch (const std::exception&) {
    ++undecodable_;
    return std::nullopt;
  }
}

void OutputComparison::add_recorded(const uint8_t* data, std::size_t size) {
  const std::optional<Value> decoded = decode(data, size);
  if (!decoded) return;
  const Value& v = *decoded;
  const Value* echo = v.find(contract_.echo_field);
  if (!echo) return;
  auto [it, added] = recorded_.try_emplace(echo->unsigned_integer);
  if (!added) ++recorded_repeats_;  // the later answer is the original's last word
  it->second = flatten(v);
  evaluated_ = false;
}

std::optional<double> OutputComparison::recorded_field(uint64_t echo, const std::string& path) const {
  auto it = recorded_.find(echo);
  if (it == recorded_.end()) return std::nullopt;
  for (const Leaf& leaf : it->second)
    if (leaf.path == path && leaf.numeric) return leaf.number;
  return std::nullopt;
}

bool OutputComparison::compare(const std::vector<Leaf>& recorded, const std::vector<Leaf>& replayed, uint64_t echo,
                               std::map<std::string, FieldDifference>* worst,
                               std::optional<FieldDifference>* first) const {
  bool within = replayed.size() == recorded.size();
  for (std::size_t i = 0; i < replayed.size() && i < recorded.size(); ++i) {
    const Leaf& a = recorded[i];
    const Leaf& b = replayed[i];
    const ToleranceRule* rule = rule_for(a.path);
    if (rule && rule->ignore) continue;
    const double tolerance = rule ? rule->tolerance : (a.real ? 1e-9 : 0.0);
    double difference = 0.0;
    if (a.path != b.path || a.numeric != b.numeric) {
      difference = std::numeric_limits<double>::infinity();
    } else if (!a.numeric || (tolerance == 0.0 && !a.real)) {
      difference = a.text == b.text ? 0.0 : (a.numeric ? std::fabs(a.number - b.number) : std::numeric_limits<double>::infinity());
      if (a.text != b.text && difference == 0.0) difference = std::numeric_limits<double>::min();  // beyond double precision
    } else if (std::isnan(a.number) || std::isnan(b.number)) {
      difference = std::isnan(a.number) && std::isnan(b.number) ? 0.0 : std::numeric_limits<double>::infinity();
    } else {
      difference = a.number == b.number ? 0.0 : std::fabs(a.number - b.number);
    }
    FieldDifference d{a.path, difference, tolerance, a.text, b.text, echo};
    if (worst) {
      auto [w, added] = worst->try_emplace(a.path, d);
      if (!added && difference > w->second.difference) w->second = d;
    }
    if (difference > tolerance) {
      within = false;
      if (first && !*first) *first = d;
    }
  }
  if (!within && first && !*first) {
    *first = FieldDifference{"(fields)", std::numeric_limits<double>::infinity(), 0.0,
                             std::to_string(recorded.size()) + " fields", std::to_string(replayed.size()) + " fields",
                             echo};
  }
  return within;
}

bool OutputComparison::add_replayed(const uint8_t* data, std::size_t size) {
  const std::optional<Value> decoded = decode(data, size);
  if (!decoded) return false;
  const Value& v = *decoded;
  const Value* echo_value = v.find(contract_.echo_field);
  if (!echo_value) return false;
  const uint64_t echo = echo_value->unsigned_integer;
  auto recorded = recorded_.find(echo);
  if (recorded == recorded_.end()) {
    ++unrecorded_;
    return true;
  }
  const Value* own_seq = v.find("header.seq");
  auto [it, added] = replayed_.try_emplace(echo);
  if (!added) ++replayed_repeats_;  // the later answer is the component's last word
  it->second.header_seq = own_seq ? own_seq->unsigned_integer : 0;
  it->second.leaves = flatten(v);
  evaluated_ = false;
  if (excluded_.count(echo)) return true;  // warm-up: answered, not compared
  return compare(recorded->second, it->second.leaves, echo, nullptr, nullptr);
}

void OutputComparison::evaluate() const {
  if (evaluated_) return;
  matched_ = mismatched_ = 0;
  worst_.clear();
  first_mismatch_.reset();
  for (const auto& [echo, replayed] : replayed_) {  // by input seq: the first mismatch is the earliest input's
    if (excluded_.count(echo)) continue;
    auto recorded = recorded_.find(echo);
    if (recorded == recorded_.end()) continue;
    if (compare(recorded->second, replayed.leaves, echo, &worst_, &first_mismatch_)) {
      ++matched_;
    } else {
      ++mismatched_;
    }
  }
  evaluated_ = true;
}

}  // namespace hx::recorder
