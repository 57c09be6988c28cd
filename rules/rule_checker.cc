#include "rules/rule_checker.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace ihm::rules {
namespace {

// One step as the rules see it: who touches the object, and the poses they need.
struct StepState {
  double t_s = 0.0;
  Phase phase = Phase::kSetup;
  std::optional<Pose> X_WO;
  std::map<int, Pose> X_WH;  // per hand: its first declared body with a pose
  std::map<int, std::vector<LogContact>> hand_contacts;  // normals oriented into the object
  std::set<std::string> supports;                        // fixtures and ground touching the object
  bool external = false;                                 // an external force or intervention entry
};

std::string Fmt(double x, int digits = 3) {
  std::ostringstream out;
  out.precision(digits);
  out << x;
  return out.str();
}

bool IsExternalEntry(const nlohmann::ordered_json& extra) {
  for (const char* key : {"external_forces", "external_wrenches"}) {
    const auto it = extra.find(key);
    if (it != extra.end() && !(it->is_array() && it->empty()) && !it->is_null()) return true;
  }
  const auto it = extra.find("intervention");
  return it != extra.end() && it->is_boolean() && it->get<bool>();
}

std::vector<StepState> Summarise(const LogHeader& header, const std::vector<LogStep>& steps,
                                 const RuleConfig& config) {
  std::string object;
  std::map<int, std::vector<std::string>> hand_bodies;
  for (const auto& b : header.bodies) {
    if (b.role == BodyRole::kObject) object = b.name;
    if (b.role == BodyRole::kHand) hand_bodies[b.hand].push_back(b.name);
  }
  std::vector<StepState> out;
  out.reserve(steps.size());
  for (const auto& step : steps) {
    StepState s;
    s.t_s = step.t_s;
    s.phase = step.phase;
    if (const auto it = step.X_WB.find(object); it != step.X_WB.end()) s.X_WO = it->second;
    for (const auto& [hand, bodies] : hand_bodies) {
      for (const auto& name : bodies) {
        if (const auto it = step.X_WB.find(name); it != step.X_WB.end()) {
          s.X_WH.emplace(hand, it->second);
          break;
        }
      }
    }
    for (const auto& c : step.contacts) {
      if (c.normal_force_n <= config.contact_force_n) continue;
      if (c.a != object && c.b != object) continue;
      const std::string& other = c.a == object ? c.b : c.a;
      const LogBody* body = header.FindBody(other);
      // The log's normal points from b into a: turn it to point into the object.
      LogContact oriented = c;
      if (c.b == object) oriented.normal_W = -c.normal_W;
      oriented.a = object;
      oriented.b = other;
      if (body->role == BodyRole::kHand) {
        s.hand_contacts[body->hand].push_back(oriented);
      } else {
        s.supports.insert(other);
      }
    }
    s.external = IsExternalEntry(step.extra);
    out.push_back(std::move(s));
  }
  return out;
}

// Merges consecutive steps that share a condition into intervals.
class Intervals {
 public:
  // Call once per step in order; `active` says whether the condition holds at this step.
  void Step(double t_s, bool active, const std::set<std::string>& bodies = {}) {
    if (active) {
      if (!open_) {
        open_ = true;
        start_ = t_s;
        bodies_.clear();
      }
      end_ = t_s;
      bodies_.insert(bodies.begin(), bodies.end());
    } else {
      Close();
    }
  }
  void Close() {
    if (open_) done_.push_back({start_, end_, {bodies_.begin(), bodies_.end()}});
    open_ = false;
  }
  struct Span {
    double start, end;
    std::vector<std::string> bodies;
  };
  const std::vector<Span>& spans() {
    Close();
    return done_;
  }

 private:
  bool open_ = false;
  double start_ = 0.0, end_ = 0.0;
  std::set<std::string> bodies_;
  std::vector<Span> done_;
};

bool TouchedBy(const StepState& s, int hand) {
  const auto it = s.hand_contacts.find(hand);
  return it != s.hand_contacts.end() && !it->second.empty();
}

bool TouchedByRobot(const StepState& s) { return !s.hand_contacts.empty(); }

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

void CheckHold(const std::vector<StepState>& states, Phase phase, const LogHeader& header, int hand,
               bool contacts_logged, const RuleConfig& config, Verdict* verdict) {
  const char* name = phase == Phase::kHoldInitial ? "initial" : "final";
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (states[i].phase == phase) idx.push_back(i);
  }
  if (idx.empty()) {
    const double t = states.empty() ? 0.0 : states.back().t_s;
    verdict->violations.push_back(
        {kRuleHold, t, t, {}, std::string("no ") + name + " hold was recorded"});
    return;
  }
  const double t0 = states[idx.front()].t_s;
  const double t_next = idx.back() + 1 < states.size() ? states[idx.back() + 1].t_s
                                                       : states[idx.back()].t_s + header.dt_s;
  const double duration = t_next - t0;
  if (duration < config.hold_s - config.hold_duration_slack_s) {
    verdict->violations.push_back({kRuleHold,
                                   t0,
                                   t_next,
                                   {},
                                   std::string("the ") + name + " hold lasted " + Fmt(duration) +
                                       " s, less than the " + Fmt(config.hold_s) +
                                       " s of the rule set " + config.name});
  }

  Intervals others, released, drift;
  std::optional<Pose> X_HO_start;
  double worst_mm = 0.0, worst_deg = 0.0;
  bool poses_seen = false;
  for (std::size_t i : idx) {
    const StepState& s = states[i];
    std::set<std::string> foreign(s.supports.begin(), s.supports.end());
    for (const auto& [k, contacts] : s.hand_contacts) {
      if (k == hand) continue;
      for (const auto& c : contacts) foreign.insert(c.b);
    }
    others.Step(s.t_s, !foreign.empty(), foreign);
    released.Step(s.t_s, !TouchedBy(s, hand));
    const auto palm = s.X_WH.find(hand);
    bool drifted = false;
    if (s.X_WO && palm != s.X_WH.end()) {
      poses_seen = true;
      const Pose X_HO = palm->second.inverse() * *s.X_WO;
      if (!X_HO_start) X_HO_start = X_HO;
      const double dp = (X_HO.translation() - X_HO_start->translation()).norm();
      const double dr = X_HO.rotation().angularDistance(X_HO_start->rotation());
      worst_mm = std::max(worst_mm, dp * 1000);
      worst_deg = std::max(worst_deg, dr * 180 / 3.14159265358979);
      drifted = dp > config.hold_position_tolerance_m || dr > config.hold_orientation_tolerance_rad;
    }
    drift.Step(s.t_s, drifted);
  }
  // Without contacts the log cannot say who touched the object, only how the hand moved on it.
  if (!contacts_logged) {
    others = Intervals();
    released = Intervals();
  }
  for (const auto& span : others.spans()) {
    verdict->violations.push_back({kRuleHold, span.start, span.end, span.bodies,
                                   std::string("during the ") + name + " hold the object touched " +
                                       Join(span.bodies) + ", not only the manipulating hand"});
  }
  for (const auto& span : released.spans()) {
    verdict->violations.push_back({kRuleHold,
                                   span.start,
                                   span.end,
                                   {},
                                   std::string("during the ") + name +
                                       " hold the object was not in hand " + std::to_string(hand) +
                                       "'s grasp"});
  }
  const auto& drifts = drift.spans();
  if (!drifts.empty()) {
    verdict->violations.push_back(
        {kRuleHold,
         drifts.front().start,
         drifts.back().end,
         {},
         std::string("during the ") + name + " hold the hand moved " + Fmt(worst_mm) + " mm and " +
             Fmt(worst_deg) + " degrees relative to the object (limits " +
             Fmt(config.hold_position_tolerance_m * 1000) + " mm, " +
             Fmt(config.hold_orientation_tolerance_rad * 180 / 3.14159265358979) + " degrees)"});
  }
  if (!poses_seen) {
    verdict->violations.push_back({kRuleHold,
                                   t0,
                                   t_next,
                                   {},
                                   std::string("the ") + name +
                                       " hold cannot be checked: the log has no poses of the "
                                       "object and of hand " +
                                       std::to_string(hand) + " during it"});
  }
}

// Stretches without robot contact after the initial hold: tossed and caught (allowed), landed on a
// support (R-toss), released onto a support and picked up again (R-regrasp), or gone (dropped).
void CheckReleases(const std::vector<StepState>& states, Verdict* verdict) {
  std::size_t i = 0;
  auto in_play = [&](std::size_t k) {
    return states[k].phase == Phase::kExecute || states[k].phase == Phase::kHoldFinal;
  };
  while (i < states.size()) {
    if (!in_play(i) || TouchedByRobot(states[i])) {
      ++i;
      continue;
    }
    const std::size_t start = i;
    std::set<std::string> supports;
    std::optional<double> first_support;
    while (i < states.size() && in_play(i) && !TouchedByRobot(states[i])) {
      if (!states[i].supports.empty() && !first_support) first_support = states[i].t_s;
      supports.insert(states[i].supports.begin(), states[i].supports.end());
      ++i;
    }
    const bool regained = i < states.size() && in_play(i);
    const double t_start = states[start].t_s;
    const double t_end = regained ? states[i].t_s : states[i - 1].t_s;
    const std::vector<std::string> bodies(supports.begin(), supports.end());
    const bool flew = states[start].supports.empty();
    if (!supports.empty() && flew) {
      verdict->violations.push_back(
          {kRuleToss, t_start, *first_support, bodies,
           "the object left the hand and landed on " + Join(bodies) + " before it was caught"});
    } else if (!supports.empty() && regained) {
      verdict->violations.push_back(
          {kRuleRegrasp, t_start, t_end, bodies,
           "the object rested on " + Join(bodies) +
               " with no robot contact and was grasped again (pick-and-place)"});
    } else if (supports.empty() && regained) {
      verdict->allowed.push_back({"toss", t_start, t_end, {}});
    }
    if (!regained && !verdict->dropped_at_s) verdict->dropped_at_s = t_start;
  }
}

void CheckSecondHand(const std::vector<StepState>& states, int hand, const RuleConfig& config,
                     Verdict* verdict) {
  std::map<int, Intervals> squeeze, alone, push;
  for (const StepState& s : states) {
    if (s.phase == Phase::kSetup) continue;
    std::set<int> seen;
    for (const auto& [k, contacts] : s.hand_contacts) {
      if (k == hand) continue;
      seen.insert(k);
      bool squeezing = false;
      std::set<std::string> bodies;
      for (std::size_t a = 0; a < contacts.size(); ++a) {
        bodies.insert(contacts[a].b);
        for (std::size_t b = a + 1; b < contacts.size(); ++b) {
          const double cos =
              contacts[a].normal_W.normalized().dot(contacts[b].normal_W.normalized());
          squeezing |= contacts[a].b != contacts[b].b && cos < config.squeeze_normal_cos;
        }
      }
      const bool carried_alone = !TouchedBy(s, hand);
      squeeze[k].Step(s.t_s, squeezing, bodies);
      alone[k].Step(s.t_s, carried_alone && !squeezing, bodies);
      push[k].Step(s.t_s, !squeezing && !carried_alone, bodies);
    }
    for (auto* group : {&squeeze, &alone, &push}) {
      for (auto& [k, intervals] : *group) {
        if (!seen.count(k)) intervals.Step(s.t_s, false);
      }
    }
  }
  for (auto& [k, intervals] : squeeze) {
    for (const auto& span : intervals.spans()) {
      verdict->violations.push_back({kRuleSecondHand, span.start, span.end, span.bodies,
                                     "hand " + std::to_string(k) +
                                         " held the object, squeezing it between " +
                                         Join(span.bodies)});
    }
  }
  for (auto& [k, intervals] : alone) {
    for (const auto& span : intervals.spans()) {
      verdict->violations.push_back(
          {kRuleSecondHand, span.start, span.end, span.bodies,
           "hand " + std::to_string(k) + " alone carried the object (handover)"});
    }
  }
  for (auto& [k, intervals] : push) {
    for (const auto& span : intervals.spans())
      verdict->allowed.push_back({"second-hand push", span.start, span.end, span.bodies});
  }
}

void CheckPushes(const std::vector<StepState>& states, Verdict* verdict) {
  Intervals pushes;
  for (const StepState& s : states) {
    pushes.Step(s.t_s, s.phase == Phase::kExecute && TouchedByRobot(s) && !s.supports.empty(),
                s.supports);
  }
  for (const auto& span : pushes.spans())
    verdict->allowed.push_back({"push", span.start, span.end, span.bodies});
}

void CheckInterventions(const std::vector<StepState>& states, const RuleConfig& config,
                        Verdict* verdict) {
  const StepState* last = nullptr;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double angular_speed = 0.0;
  for (const StepState& s : states) {
    if (s.external) {
      verdict->violations.push_back(
          {kRuleIntervene, s.t_s, s.t_s, {}, "an external force or intervention was logged"});
    }
    if (!s.X_WO) continue;
    if (last != nullptr && s.t_s > last->t_s && s.phase != Phase::kSetup) {
      // Compare the step with what the last velocity predicts.
      const double dt = s.t_s - last->t_s;
      const Eigen::Vector3d step = s.X_WO->translation() - last->X_WO->translation();
      const double turn = s.X_WO->rotation().angularDistance(last->X_WO->rotation());
      const double miss = (step - velocity * dt).norm();
      const double turn_miss = std::abs(turn - angular_speed * dt);
      const bool jump = (miss > config.min_jump_m && miss > config.max_speed_change_m_s * dt) ||
                        (turn_miss > config.min_jump_rad &&
                         turn_miss > config.max_angular_speed_change_rad_s * dt);
      if (jump) {
        verdict->violations.push_back({kRuleIntervene,
                                       last->t_s,
                                       s.t_s,
                                       {},
                                       "the object jumped " + Fmt(step.norm() * 1000) + " mm and " +
                                           Fmt(turn * 180 / 3.14159265358979) + " degrees in " +
                                           Fmt(dt * 1000) +
                                           " ms, more than any modelled contact can move it"});
        velocity.setZero();
        angular_speed = 0.0;
      } else {
        velocity = step / dt;
        angular_speed = turn / dt;
      }
    }
    last = &s;
  }
}

int ManipulatingHand(const std::vector<StepState>& states) {
  for (Phase phase : {Phase::kHoldInitial, Phase::kSetup, Phase::kExecute}) {
    for (const StepState& s : states) {
      if (s.phase != phase || s.hand_contacts.empty()) continue;
      // The hand with the most contacts; ties go to the lower index.
      int best = s.hand_contacts.begin()->first;
      for (const auto& [k, contacts] : s.hand_contacts) {
        if (contacts.size() > s.hand_contacts.at(best).size()) best = k;
      }
      return best;
    }
  }
  return 0;
}

}  // namespace

std::string Verdict::outcome() const {
  if (!violations.empty()) return "violation";
  if (!undecided.empty()) return "undecided";
  if (dropped_at_s) return "dropped";
  return "success";
}

Verdict CheckSteps(const LogHeader& header, const std::vector<LogStep>& steps,
                   const RuleConfig& config) {
  const std::vector<StepState> states = Summarise(header, steps, config);
  Verdict verdict;
  verdict.rules = config.name;
  verdict.steps = static_cast<int>(steps.size());
  verdict.manipulating_hand = ManipulatingHand(states);
  // A poses-only recording: the holds' drift and length and teleports are decided; what needs to
  // know who touched the object is not (geometry from the bodies' shapes is not built yet).
  const bool contacts_logged =
      std::any_of(steps.begin(), steps.end(), [](const LogStep& s) { return !s.contacts.empty(); });
  if (!contacts_logged) {
    for (const char* rule : {"R-hold (who touched the object in the holds)", "R-regrasp", "R-toss",
                             "R-second-hand", "drops"}) {
      verdict.undecided.push_back(std::string(rule) +
                                  ": the log records no contacts (a poses-only recording?)");
    }
  }
  CheckHold(states, Phase::kHoldInitial, header, verdict.manipulating_hand, contacts_logged, config,
            &verdict);
  if (contacts_logged) CheckReleases(states, &verdict);
  // A final hold is owed only by an object still in the robot's hands when it begins.
  const auto final_hold = std::find_if(states.begin(), states.end(), [](const StepState& s) {
    return s.phase == Phase::kHoldFinal;
  });
  if (!verdict.dropped_at_s ||
      (final_hold != states.end() && final_hold->t_s <= *verdict.dropped_at_s)) {
    CheckHold(states, Phase::kHoldFinal, header, verdict.manipulating_hand, contacts_logged, config,
              &verdict);
  }
  if (contacts_logged) {
    CheckSecondHand(states, verdict.manipulating_hand, config, &verdict);
    CheckPushes(states, &verdict);
  }
  CheckInterventions(states, config, &verdict);
  std::stable_sort(
      verdict.violations.begin(), verdict.violations.end(),
      [](const RuleViolation& a, const RuleViolation& b) { return a.t_start_s < b.t_start_s; });
  return verdict;
}

Verdict CheckLog(const std::filesystem::path& log, const RuleConfig& config) {
  LogReader reader(log);
  return CheckReader(reader, config);
}

Verdict CheckReader(LogReader& reader, const RuleConfig& config) {
  std::vector<LogStep> steps;
  LogStep step;
  while (reader.Next(&step)) steps.push_back(step);
  Verdict verdict = CheckSteps(reader.header(), steps, config);
  verdict.truncated_line = reader.truncated_last_line();
  return verdict;
}

}  // namespace ihm::rules
