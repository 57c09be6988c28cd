#pragma once
// "auto": the first of toss (its spin about the grasp axis, or its regrasp in flight), pivot,
// push and bimanual that can attempt the task's change in this scene (each strategy's own Plan
// decides), with its default parameters; when none can alone, dmg, which plans a sequence of them
// on the manipulation graph; infeasible, with every candidate's reason, when that fails too. The
// choice depends on the task and scene only, so it is the same in every trial of a task in a
// scene; the record names the strategy "auto" and its strategy_report the one chosen. Toss goes
// first because it landed every kind of change in the suites closer than the others (turns that
// gravity pivoting misses or drops, slides that push makes half way; docs/strategies.md); the
// rest, gentler, take what it will not throw.
#include <memory>
#include <string>
#include <vector>

#include "strategies/strategy.h"

namespace ihm::strategies {

class AutoStrategy final : public Strategy {
 public:
  AutoStrategy();
  std::string name() const override { return "auto"; }
  std::optional<std::string> Plan(const TrialContext& context) override;
  bool Act(const TrialContext& context, double t_s) override;
  double offline_s() const override;
  nlohmann::ordered_json report() const override;
  // The strategy Plan chose, or nullptr before Plan or when none could.
  const Strategy* chosen() const { return chosen_; }

 private:
  std::vector<std::unique_ptr<Strategy>> candidates_;
  Strategy* chosen_ = nullptr;
};

}  // namespace ihm::strategies
