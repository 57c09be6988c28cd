#pragma once
// "auto": the first of pivot, push, bimanual and toss that can attempt the task's change in this
// scene (each strategy's own Plan decides), with its default parameters; infeasible, with every
// candidate's reason, when none can. The choice depends on the task and scene only (the order
// is fixed: pivot, push, bimanual, toss: the gentler first), so it is the same in every trial of a task in a scene; the
// record names the strategy "auto".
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
  // The strategy Plan chose, or nullptr before Plan or when none could.
  const Strategy* chosen() const { return chosen_; }

 private:
  std::vector<std::unique_ptr<Strategy>> candidates_;
  Strategy* chosen_ = nullptr;
};

}  // namespace ihm::strategies
