// ihmbench strategies: each strategy's parameters with the values they take when not given, as
// the strategies themselves read them (a strategy's ParamReader), so the list cannot drift.
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "core/input_error.h"
#include "strategies/strategy.h"

namespace ihm::apps {
namespace {

// A strategy's parameters; scripted has only its required keyframes, described rather than read.
nlohmann::ordered_json ParametersOf(const std::string& name) {
  if (name == "scripted") {
    return {{"keyframes",
             "required: [{\"t_s\", \"hand\", \"translate_m\", \"rotate_deg\", \"teleport_m\", "
             "\"grip_force_n\"}, ...]"}};
  }
  return strategies::MakeStrategy(name, nlohmann::ordered_json::object(), "strategies")
      ->parameters();
}

}  // namespace

int RunStrategies(const StrategiesCommandOptions& options) {
  nlohmann::ordered_json all = nlohmann::ordered_json::object();
  for (const char* name : strategies::kStrategyNames) {
    if (options.name.empty() || options.name == name) all[name] = ParametersOf(name);
  }
  if (all.empty()) {
    throw InputError("strategies", "",
                     "unknown strategy \"" + options.name +
                         "\" (expected hold, scripted, pivot, push, bimanual, toss, auto or dmg)");
  }
  if (options.json) {
    std::printf("%s\n", all.dump().c_str());
    return 0;
  }
  for (const auto& [name, parameters] : all.items()) {
    std::printf("%s:%s\n", name.c_str(), parameters.empty() ? " no parameters" : "");
    for (const auto& [key, value] : parameters.items()) {
      const std::string shown = value.is_null()     ? "(chosen when planning)"
                                : value.is_string() ? value.get<std::string>()
                                                    : value.dump();
      std::printf("  %-22s %s\n", key.c_str(), shown.c_str());
    }
  }
  std::printf(
      "(docs/strategies.md says what each does; give them as --params '{\"key\": value}' or in a "
      "suite)\n");
  return 0;
}

}  // namespace ihm::apps
