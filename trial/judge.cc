#include "trial/judge.h"

#include "core/format.h"
#include "scoring/pose_errors.h"

namespace ihm::trial {

Outcome OutcomeOf(Stop stop) {
  switch (stop) {
    case Stop::kCannotHold:
    case Stop::kInfeasible:
      return Outcome::kInfeasible;
    case Stop::kSetupDiscarded:
      return Outcome::kDiscarded;
    case Stop::kDiverged:
      return Outcome::kError;
    case Stop::kFellAway:
      return Outcome::kDropped;
  }
  return Outcome::kError;
}

void Judge(const std::optional<ProtocolStop>& stop, const rules::Verdict& verdict,
           TrialRecord* record) {
  const bool fell_away = stop && stop->stop == Stop::kFellAway;
  if (stop && !fell_away) {
    record->outcome = OutcomeOf(stop->stop);
    record->cause = stop->why;
    return;
  }
  for (const auto& v : verdict.violations)
    record->violations.push_back({v.rule, v.t_start_s, v.sentence});
  if (!verdict.violations.empty()) {
    record->outcome = Outcome::kViolation;
    record->cause = verdict.violations.front().rule + ": " + verdict.violations.front().sentence;
  } else if (verdict.dropped_at_s) {
    record->outcome = Outcome::kDropped;
    record->cause = "the object left the hand at " + FormatNumber(*verdict.dropped_at_s) + " s";
  } else if (fell_away) {
    record->outcome = Outcome::kDropped;  // gone, whatever the log's last steps showed
    record->cause = stop->why;
  } else {
    record->outcome = Outcome::kSuccess;
  }
}

void JudgeRecorded(TrialRecord* record) {
  if (!record->setup.discarded.value_or(false) || record->outcome == Outcome::kInfeasible) return;
  const PoseErrors errors = record->setup.errors.value_or(PoseErrors{});
  record->outcome = Outcome::kDiscarded;
  record->cause = scoring::SetupDiscardReason(errors.err_pos_pct, errors.err_or_pct.value_or(0.0));
}

}  // namespace ihm::trial
