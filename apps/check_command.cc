#include <cstdio>

#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "core/input_error.h"
#include "rules/hardware_audit.h"
#include "rules/rule_checker.h"
#include "rules/rule_set.h"

namespace ihm::apps {
namespace {

nlohmann::ordered_json AuditJson(const rules::HardwareAudit& audit) {
  if (audit.unaudited) return {{"unaudited", *audit.unaudited}};
  nlohmann::ordered_json hands = nlohmann::ordered_json::array();
  for (const auto& h : audit.hands) {
    hands.push_back({{"hand", h.hand},
                     {"speed_m_s", h.speed_m_s},
                     {"accel_m_s2", h.accel_m_s2},
                     {"angular_speed_rad_s", h.angular_speed_rad_s},
                     {"finger_speed_m_s", h.finger_speed_m_s},
                     {"from_base_m", h.from_base_m ? nlohmann::ordered_json(*h.from_base_m)
                                                   : nlohmann::ordered_json(nullptr)}});
  }
  nlohmann::ordered_json over = nlohmann::ordered_json::array();
  for (const auto& x : audit.excesses) {
    over.push_back({{"hand", x.hand},
                    {"limit", x.limit},
                    {"measured", x.measured},
                    {"allowed", x.allowed},
                    {"t_s", x.t_s}});
  }
  return {{"limits", audit.ideal ? "none" : "hardware"}, {"hands", hands}, {"over", over}};
}

// One line of what the motions asked of the hardware, and a line per limit they went over.
void PrintAudit(const rules::HardwareAudit& audit) {
  if (audit.unaudited) {
    std::printf("  hardware: not audited (%s)\n", audit.unaudited->c_str());
    return;
  }
  for (const auto& h : audit.hands) {
    std::printf("  hardware%s: hand %d at most %.2f m/s, %.1f m/s^2, %.2f rad/s, pads %.0f mm/s",
                audit.ideal ? " (limits: none)" : "", h.hand, h.speed_m_s, h.accel_m_s2,
                h.angular_speed_rad_s, h.finger_speed_m_s * 1000);
    if (h.from_base_m) std::printf(", %.3f m from its base", *h.from_base_m);
    std::printf("\n");
  }
  for (const auto& x : audit.excesses) {
    std::printf("  hardware over its limit: hand %d %s %.3f (allowed %.3f) at %.2f s\n", x.hand,
                x.limit.c_str(), x.measured, x.allowed, x.t_s);
  }
}

nlohmann::ordered_json VerdictJson(const std::string& log, const rules::Verdict& v) {
  nlohmann::ordered_json j = {{"log", log},
                              {"rules", v.rules},
                              {"outcome", v.outcome()},
                              {"steps", v.steps},
                              {"manipulating_hand", v.manipulating_hand}};
  nlohmann::ordered_json violations = nlohmann::ordered_json::array();
  for (const auto& x : v.violations) {
    violations.push_back({{"rule", x.rule},
                          {"t_start_s", x.t_start_s},
                          {"t_end_s", x.t_end_s},
                          {"bodies", x.bodies},
                          {"detail", x.sentence},
                          {"evidence", x.evidence}});
  }
  j["violations"] = violations;
  j["undecided"] = v.undecided;
  j["contact_evidence"] = v.contact_evidence;
  j["notes"] = v.notes;
  nlohmann::ordered_json allowed = nlohmann::ordered_json::array();
  for (const auto& a : v.allowed) {
    allowed.push_back({{"what", a.what},
                       {"t_start_s", a.t_start_s},
                       {"t_end_s", a.t_end_s},
                       {"bodies", a.bodies}});
  }
  j["allowed"] = allowed;
  j["dropped_at_s"] =
      v.dropped_at_s ? nlohmann::ordered_json(*v.dropped_at_s) : nlohmann::ordered_json(nullptr);
  j["truncated_line"] = v.truncated_line ? nlohmann::ordered_json(*v.truncated_line)
                                         : nlohmann::ordered_json(nullptr);
  return j;
}

std::string Bodies(const std::vector<std::string>& bodies) {
  std::string out;
  for (const auto& b : bodies) out += (out.empty() ? "" : ", ") + b;
  return out.empty() ? "" : " [" + out + "]";
}

}  // namespace

int RunCheck(const CheckCommandOptions& options) {
  const rules::RuleConfig rule_set = rules::ReadRuleSet(options.rules);  // bad: nothing checked
  bool malformed = false, violated = false, undecided = false;
  for (const auto& log : options.logs) {
    rules::Verdict v;
    rules::HardwareAudit audit;
    bool cut_short = false;
    try {
      LogReader reader(log);
      std::vector<LogStep> steps;
      LogStep step;
      while (reader.Next(&step)) steps.push_back(step);
      std::string no_geometry;
      const std::unique_ptr<rules::LogGeometry> geometry =
          options.geometry ? rules::LoadLogGeometry(reader.header(), log, &no_geometry) : nullptr;
      v = rules::CheckSteps(reader.header(), steps, rule_set, geometry.get());
      if (!no_geometry.empty()) v.notes.push_back(no_geometry);
      v.truncated_line = reader.truncated_last_line();
      cut_short = reader.cut_short();
      audit = rules::AuditHardware(reader.header(), steps);
    } catch (const InputError& e) {
      // One line for this log; the others are still checked.
      std::fprintf(stderr, "%s\n", e.what());
      if (options.json)
        std::printf("%s\n",
                    nlohmann::ordered_json({{"log", log}, {"error", e.what()}}).dump().c_str());
      malformed = true;
      continue;
    }
    violated |= !v.violations.empty();
    undecided |= !v.undecided.empty();
    if (options.json) {
      nlohmann::ordered_json j = VerdictJson(log, v);
      j["hardware"] = AuditJson(audit);
      j["cut_short"] = cut_short;
      std::printf("%s\n", j.dump().c_str());
      continue;
    }
    std::printf(
        "%s: %s by the rule set %s (%d steps, manipulating hand %d, %zu violations; contacts "
        "from %s)\n",
        log.c_str(), v.outcome().c_str(), v.rules.c_str(), v.steps, v.manipulating_hand,
        v.violations.size(), v.contact_evidence.c_str());
    for (const auto& x : v.violations) {
      std::printf("  %-13s %8.3f-%.3f s%s: %s (%s)\n", x.rule.c_str(), x.t_start_s, x.t_end_s,
                  Bodies(x.bodies).c_str(), x.sentence.c_str(), x.evidence.c_str());
    }
    for (const auto& a : v.allowed) {
      std::printf("  allowed: %s %.3f-%.3f s%s\n", a.what.c_str(), a.t_start_s, a.t_end_s,
                  Bodies(a.bodies).c_str());
    }
    if (v.dropped_at_s) std::printf("  dropped at %.3f s\n", *v.dropped_at_s);
    for (const auto& u : v.undecided) std::printf("  undecided: %s\n", u.c_str());
    for (const auto& n : v.notes) std::printf("  note: %s\n", n.c_str());
    PrintAudit(audit);
    if (v.truncated_line) {
      std::printf(
          "  note: line %d is cut short (a writer stopped mid-line?); the lines before it were "
          "checked\n",
          *v.truncated_line);
    }
    if (cut_short)
      std::printf(
          "  note: the gzip stream stops before its end (no trailer): the log's last steps may be "
          "missing\n");
  }
  if (malformed) return 2;
  if (violated) return 3;
  return undecided ? 4 : 0;
}

}  // namespace ihm::apps
