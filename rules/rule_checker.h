#pragma once
// The rule checker: reads an ihmbench.log/1 stream (from any engine or a real robot) and says
// which execution rules of the protocol were broken, and what allowed behaviour it saw.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/log.h"
#include "rules/rule_config.h"

namespace ihm::rules {

// Rule ids, as written into trial records and verdicts.
inline constexpr const char* kRuleHold = "R-hold";
inline constexpr const char* kRuleIntervene = "R-intervene";
inline constexpr const char* kRuleRegrasp = "R-regrasp";
inline constexpr const char* kRuleToss = "R-toss";  // a toss that lands on a support
inline constexpr const char* kRuleSecondHand = "R-second-hand";

struct RuleViolation {
  std::string rule;
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  std::vector<std::string> bodies;
  std::string sentence;  // one human sentence
};

// Allowed behaviour worth reporting: a push against a fixture, a toss caught in flight, a second
// hand pushing with one side.
struct AllowedEvent {
  std::string what;  // "push", "toss", "second-hand push"
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  std::vector<std::string> bodies;
};

struct Verdict {
  std::string rules;  // the rule set judged by (RuleConfig::name)
  std::vector<RuleViolation> violations;
  std::vector<AllowedEvent> allowed;
  std::optional<double> dropped_at_s;  // the object left the robot for good
  int manipulating_hand = 0;
  int steps = 0;
  std::optional<int> truncated_line;  // the log ended on a torn line (earlier lines were used)
  // Rules the log cannot decide, each "RULE: what is missing" (a poses-only recording has no
  // contacts): never a silent pass.
  std::vector<std::string> undecided;

  // "violation" beats "undecided" beats "dropped" beats "success".
  std::string outcome() const;
};

// Checks a whole log. Throws InputError for a malformed line (file:line and field).
Verdict CheckLog(const std::filesystem::path& log, const RuleConfig& config = {});
// The same for a reader already open.
Verdict CheckReader(LogReader& reader, const RuleConfig& config = {});
// The same on a header and steps in memory.
Verdict CheckSteps(const LogHeader& header, const std::vector<LogStep>& steps,
                   const RuleConfig& config = {});

}  // namespace ihm::rules
