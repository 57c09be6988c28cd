#include "core/input_error.h"
#include "core/json_keys.h"
#include "strategies/auto_strategy.h"
#include "strategies/bimanual_strategy.h"
#include "strategies/dmg_strategy.h"
#include "strategies/hold_strategy.h"
#include "strategies/pivot_strategy.h"
#include "strategies/push_strategy.h"
#include "strategies/scripted_strategy.h"
#include "strategies/strategy.h"
#include "strategies/toss_strategy.h"

namespace ihm::strategies {

std::unique_ptr<Strategy> MakeStrategy(const std::string& name,
                                       const nlohmann::ordered_json& params,
                                       const std::string& where) {
  if (name == "hold") {
    RejectUnknownKeys(params, {}, where, "params");
    return std::make_unique<HoldStrategy>();
  }
  if (name == "scripted") return ScriptedStrategy::FromParams(params, where);
  if (name == "pivot") return PivotStrategy::FromParams(params, where);
  if (name == "push") return PushStrategy::FromParams(params, where);
  if (name == "bimanual") return BimanualStrategy::FromParams(params, where);
  if (name == "toss") return TossStrategy::FromParams(params, where);
  if (name == "auto") {
    RejectUnknownKeys(params, {}, where, "params");
    return std::make_unique<AutoStrategy>();
  }
  if (name == "dmg") return DmgStrategy::FromParams(params, where);
  throw InputError(where, "strategy",
                   "unknown strategy \"" + name +
                       "\" (expected hold, scripted, pivot, push, bimanual, toss, auto or dmg)");
}

}  // namespace ihm::strategies
