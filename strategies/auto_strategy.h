#pragma once
// "auto": the first of pivot, push, bimanual and toss that can attempt the task's change in this
// scene (each strategy's own Plan decides), with its default parameters; when none can alone,
// dmg, which plans a sequence of them on the manipulation graph; infeasible, with every
// candidate's reason, when that fails too. The choice depends on the task and scene only, so it
// is the same in every trial of a task in a scene; the record names the strategy "auto" and its
// strategy_report the one chosen. Within the hardware's limits toss goes last: a real arm leaves
// it only a Franka's short spins, less precise than pivoting. An idealised robot tosses first,
// since there toss landed every kind of change closer than the others (turns that gravity
// pivoting misses or drops, slides that push makes half way; docs/strategies.md).
#include <memory>
#include <string>
#include <vector>

#include "strategies/strategy.h"

namespace ihm::strategies {

class AutoStrategy final : public Strategy {
 public:
  AutoStrategy();
  std::string name() const override { return "auto"; }
  std::optional<std::string> Plan(const PlanContext& context) override;
  bool Act(const Observation& now, CommandSink& commands) override;
  double offline_s() const override;
  double execution_plan_s() const override {
    return chosen_ != nullptr ? chosen_->execution_plan_s() : 0.0;
  }
  nlohmann::ordered_json report() const override;
  // The strategy Plan chose, or nullptr before Plan or when none could.
  const Strategy* chosen() const { return chosen_; }

 private:
  std::vector<std::unique_ptr<Strategy>> candidates_;
  Strategy* chosen_ = nullptr;
};

}  // namespace ihm::strategies
