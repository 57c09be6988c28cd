#include "strategies/auto_strategy.h"

#include <algorithm>

#include "strategies/bimanual_strategy.h"
#include "strategies/dmg_strategy.h"
#include "strategies/pivot_strategy.h"
#include "strategies/push_strategy.h"
#include "strategies/toss_strategy.h"

namespace ihm::strategies {

AutoStrategy::AutoStrategy() {
  candidates_.push_back(PivotStrategy::FromParams({}, "auto"));
  candidates_.push_back(PushStrategy::FromParams({}, "auto"));
  candidates_.push_back(BimanualStrategy::FromParams({}, "auto"));
  candidates_.push_back(TossStrategy::FromParams({}, "auto"));
  candidates_.push_back(
      DmgStrategy::FromParams({}, "auto"));  // a sequence, when no single one will do
}

std::optional<std::string> AutoStrategy::Plan(const PlanContext& context) {
  std::vector<Strategy*> order;
  for (auto& candidate : candidates_) order.push_back(candidate.get());
  // Within the hardware's limits, pivot, push and bimanual first, toss after them: a real arm's
  // throw leaves toss only the short spins of a Franka, caught within 4 % of the turn where
  // gravity pivoting lands within 2 %, and never a regrasp in flight (docs/strategies.md).
  // An idealised robot tosses first, whatever the change: gravity pivoting turns the object about
  // the pads' loaded patch, off the axis, misses a quarter turn by 1.5 cm and lets light, long
  // objects (the fork, the toy airplane) fall at 60°, where toss's spin lands every turn of the
  // demo within 0.3 cm; push slides a widening object (the banana, the spatula) barely half way,
  // where the regrasp in flight lands within a millimetre. The others stay for what toss will not
  // throw: a turn under 10°, no room to throw, a flight too long.
  if (context.world.arm(0).ideal()) {
    std::stable_partition(order.begin(), order.end(),
                          [](const Strategy* s) { return s->name() == "toss"; });
  }
  std::string reasons;
  for (Strategy* candidate : order) {
    const std::optional<std::string> why = candidate->Plan(context);
    if (!why) {
      chosen_ = candidate;
      return std::nullopt;
    }
    reasons += (reasons.empty() ? "" : "; ") + candidate->name() + ": " + *why;
  }
  return "no strategy can attempt it (" + reasons + ")";
}

double AutoStrategy::offline_s() const {
  double total = 0.0;  // a candidate that planned and refused spent it too
  for (const auto& candidate : candidates_) total += candidate->offline_s();
  return total;
}

nlohmann::ordered_json AutoStrategy::report() const {
  if (chosen_ == nullptr) return nullptr;
  nlohmann::ordered_json j = {{"chosen", chosen_->name()}};
  if (auto inner = chosen_->report(); !inner.is_null()) j["report"] = inner;
  return j;
}

bool AutoStrategy::Act(const Observation& now, CommandSink& commands) {
  return chosen_ != nullptr && chosen_->Act(now, commands);
}

}  // namespace ihm::strategies
