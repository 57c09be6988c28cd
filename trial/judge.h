#pragma once
// The one place a trial's outcome is decided. A simulated trial: what stopped the protocol early
// decides (trial/protocol.h), else the rule checker's verdict on its log: a broken rule beats a
// drop beats success. A recorded trial (a real robot's, `ihmbench score`): the 10 % rule on its
// scored setup, unless it answered infeasible.
#include <optional>
#include <string>

#include "core/trial.h"
#include "rules/rule_checker.h"

namespace ihm::trial {

// Why the protocol stopped before the end of its final hold.
enum class Stop {
  kCannotHold,      // the gripper at H_i does not hold the object: infeasible for this hand
  kSetupDiscarded,  // the paper's 10 % rule, decided as soon as setup ends
  kInfeasible,      // the strategy's plan: it cannot attempt the task here
  kDiverged,        // the simulation: error
  kFellAway,        // the object fell away from every hand (the verdict judges the release)
};

struct ProtocolStop {
  Stop stop;
  std::string why;
};

// The outcome a stop gives by itself (a fall away is a drop).
Outcome OutcomeOf(Stop stop);

// Sets record->outcome and record->cause, once.
void Judge(const std::optional<ProtocolStop>& stop, const rules::Verdict& verdict,
           TrialRecord* record);

// A recorded trial after `ScoreTrial`: discarded when its setup.discarded is set, unless it
// answered infeasible; otherwise its outcome stays as recorded.
void JudgeRecorded(TrialRecord* record);

}  // namespace ihm::trial
