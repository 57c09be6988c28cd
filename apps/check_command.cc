#include <cstdio>

#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "core/input_error.h"
#include "rules/rule_checker.h"

namespace ihm::apps {
namespace {

nlohmann::ordered_json VerdictJson(const std::string& log, const rules::Verdict& v) {
  nlohmann::ordered_json j = {{"log", log}, {"outcome", v.outcome()}, {"steps", v.steps},
                              {"manipulating_hand", v.manipulating_hand}};
  nlohmann::ordered_json violations = nlohmann::ordered_json::array();
  for (const auto& x : v.violations) {
    violations.push_back({{"rule", x.rule}, {"t_start_s", x.t_start_s}, {"t_end_s", x.t_end_s}, {"bodies", x.bodies},
                          {"detail", x.sentence}});
  }
  j["violations"] = violations;
  nlohmann::ordered_json allowed = nlohmann::ordered_json::array();
  for (const auto& a : v.allowed) {
    allowed.push_back({{"what", a.what}, {"t_start_s", a.t_start_s}, {"t_end_s", a.t_end_s}, {"bodies", a.bodies}});
  }
  j["allowed"] = allowed;
  j["dropped_at_s"] = v.dropped_at_s ? nlohmann::ordered_json(*v.dropped_at_s) : nlohmann::ordered_json(nullptr);
  j["truncated_line"] = v.truncated_line ? nlohmann::ordered_json(*v.truncated_line) : nlohmann::ordered_json(nullptr);
  return j;
}

std::string Bodies(const std::vector<std::string>& bodies) {
  std::string out;
  for (const auto& b : bodies) out += (out.empty() ? "" : ", ") + b;
  return out.empty() ? "" : " [" + out + "]";
}

}  // namespace

int RunCheck(const CheckCommandOptions& options) {
  bool malformed = false, violated = false;
  for (const auto& log : options.logs) {
    rules::Verdict v;
    try {
      v = rules::CheckLog(log);
    } catch (const InputError& e) {
      // One line for this log; the others are still checked.
      std::fprintf(stderr, "%s\n", e.what());
      if (options.json) std::printf("%s\n", nlohmann::ordered_json({{"log", log}, {"error", e.what()}}).dump().c_str());
      malformed = true;
      continue;
    }
    violated |= !v.violations.empty();
    if (options.json) {
      std::printf("%s\n", VerdictJson(log, v).dump().c_str());
      continue;
    }
    std::printf("%s: %s (%d steps, manipulating hand %d, %zu violations)\n", log.c_str(), v.outcome().c_str(), v.steps,
                v.manipulating_hand, v.violations.size());
    for (const auto& x : v.violations) {
      std::printf("  %-13s %8.3f-%.3f s%s: %s\n", x.rule.c_str(), x.t_start_s, x.t_end_s, Bodies(x.bodies).c_str(),
                  x.sentence.c_str());
    }
    for (const auto& a : v.allowed) {
      std::printf("  allowed: %s %.3f-%.3f s%s\n", a.what.c_str(), a.t_start_s, a.t_end_s, Bodies(a.bodies).c_str());
    }
    if (v.dropped_at_s) std::printf("  dropped at %.3f s\n", *v.dropped_at_s);
    if (v.truncated_line) {
      std::printf("  note: line %d is cut short (a writer stopped mid-line?); the lines before it were checked\n",
                  *v.truncated_line);
    }
  }
  if (malformed) return 2;
  return violated ? 3 : 0;
}

}  // namespace ihm::apps
