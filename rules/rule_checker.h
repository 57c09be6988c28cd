#pragma once
// The rule checker: reads an ihmbench.log/1 stream (from any engine or a real robot) and says
// which execution rules of the protocol were broken, and what allowed behaviour it saw.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/log.h"
#include "rules/log_geometry.h"
#include "rules/rule_config.h"

namespace ihm::rules {

// Rule ids, as written into trial records and verdicts.
inline constexpr const char* kRuleHold = "R-hold";
inline constexpr const char* kRuleIntervene = "R-intervene";
inline constexpr const char* kRuleRegrasp = "R-regrasp";
inline constexpr const char* kRuleToss = "R-toss";  // a toss that lands on a support
inline constexpr const char* kRuleSecondHand = "R-second-hand";
// Not one of the paper's rules: the log contradicts itself (a contact logged between bodies its
// poses and shapes hold apart, solids overlapping deeper than rigid bodies can), so its account
// of the trial cannot be taken as it stands.
inline constexpr const char* kRuleLog = "R-log";

// What a finding rests on (bits; EvidenceName spells them as the verdict does).
enum Evidence : int {
  kEvidenceLogged = 1,    // the log's contacts, or its entries (external forces)
  kEvidenceGeometry = 2,  // the bodies' shapes at the logged poses
  kEvidencePoses = 4,     // the poses and times alone (drift, hold length, teleports)
};
// "logged contacts", "geometry", "logged contacts and geometry", "poses".
std::string EvidenceName(int evidence);

struct RuleViolation {
  std::string rule;
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  std::vector<std::string> bodies;
  std::string sentence;  // one human sentence
  std::string evidence;  // EvidenceName of what the finding rests on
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
  // What the contact rules were judged on: EvidenceName's "logged contacts", "logged contacts
  // and geometry" or "geometry"; "nothing" when no contact rule could be decided.
  std::string contact_evidence;
  // Why the geometric cross-check did not run or left bodies out ("no shape for hand1/palm").
  std::vector<std::string> notes;

  // "violation" beats "undecided" beats "dropped" beats "success".
  std::string outcome() const;
};

// Checks a whole log, cross-checked against the bodies' shapes where its header gives them
// (LoadLogGeometry). Throws InputError for a malformed line (file:line and field).
Verdict CheckLog(const std::filesystem::path& log, const RuleConfig& config = {});
// The same for a reader already open; `log` names where relative mesh paths start.
Verdict CheckReader(LogReader& reader, const RuleConfig& config = {},
                    const std::filesystem::path& log = {});
// The same on a header and steps in memory; geometry may be null (the log's contacts alone).
Verdict CheckSteps(const LogHeader& header, const std::vector<LogStep>& steps,
                   const RuleConfig& config = {}, const LogGeometry* geometry = nullptr);

// The solids of a log's header: meshes taken from the log's folder when relative. Null when no
// body has a shape, or when a mesh is not a readable regular file of at most 256 MiB or holds
// no triangles; then *why says so (the check goes on without geometry, and says that too).
std::unique_ptr<LogGeometry> LoadLogGeometry(const LogHeader& header,
                                             const std::filesystem::path& log, std::string* why);

}  // namespace ihm::rules
