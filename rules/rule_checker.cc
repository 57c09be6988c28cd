#include "rules/rule_checker.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "core/format.h"
#include "core/input_error.h"
#include "rules/internal/geometric_cross_check.h"
#include "rules/internal/step_state.h"

namespace ihm::rules {
namespace {

using internal::CountTouch;
using internal::GeometricCrossCheck;
using internal::Intervals;
using internal::StepState;

bool IsExternalEntry(const nlohmann::ordered_json& extra) {
  for (const char* key : {"external_forces", "external_wrenches"}) {
    const auto it = extra.find(key);
    if (it != extra.end() && !(it->is_array() && it->empty()) && !it->is_null()) return true;
  }
  const auto it = extra.find("intervention");
  return it != extra.end() && it->is_boolean() && it->get<bool>();
}

// The log's own contacts of one step, over the force threshold.
void CountLoggedContacts(const LogHeader& header, const LogStep& step, const std::string& object,
                         const RuleConfig& config, StepState* s) {
  for (const auto& c : step.contacts) {
    if (c.normal_force_n <= config.contact_force_n) continue;
    if (c.a != object && c.b != object) continue;
    const std::string& other = c.a == object ? c.b : c.a;
    // The log's normal points from b into a: turn it to point into the object.
    LogContact oriented = c;
    if (c.b == object) oriented.normal_W = -c.normal_W;
    oriented.a = object;
    oriented.b = other;
    CountTouch(*header.FindBody(other), oriented, kEvidenceLogged, s);
  }
}

std::vector<StepState> Summarise(const LogHeader& header, const std::vector<LogStep>& steps,
                                 const RuleConfig& config, bool contacts_logged,
                                 GeometricCrossCheck* cross_check) {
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
    if (contacts_logged) s.apart_evidence |= kEvidenceLogged;
    CountLoggedContacts(header, step, object, config, &s);
    if (cross_check != nullptr) cross_check->Step(step, object, &s);
    s.external = IsExternalEntry(step.extra);
    out.push_back(std::move(s));
  }
  return out;
}

bool TouchedBy(const StepState& s, int hand) {
  const auto it = s.hand_contacts.find(hand);
  return it != s.hand_contacts.end() && !it->second.empty();
}

bool TouchedByRobot(const StepState& s) { return !s.hand_contacts.empty(); }

// Whether two bodies of one hand press on the object from opposite sides (their normals into it
// point against each other): the hand holds it, where one pad grazing it does not.
bool Pinches(const std::vector<LogContact>& contacts, const RuleConfig& config) {
  for (std::size_t a = 0; a < contacts.size(); ++a) {
    for (std::size_t b = a + 1; b < contacts.size(); ++b) {
      if (contacts[a].b != contacts[b].b &&
          contacts[a].normal_W.normalized().dot(contacts[b].normal_W.normalized()) <
              config.squeeze_normal_cos)
        return true;
    }
  }
  return false;
}

// Held: pinched by a hand, or pressed by one against a support (a pad pushing the object onto
// the table holds it there; a pad grazing it while the table carries it does not).
bool HeldByRobot(const StepState& s, const RuleConfig& config) {
  for (const auto& [hand, contacts] : s.hand_contacts) {
    if (Pinches(contacts, config)) return true;
    for (const auto& c : contacts) {
      for (const auto& support : s.support_contacts) {
        if (c.normal_W.normalized().dot(support.normal_W.normalized()) < config.squeeze_normal_cos)
          return true;
      }
    }
  }
  return false;
}

// The evidence for the touches of `bodies` in step s.
int EvidenceOf(const StepState& s, const std::set<std::string>& bodies) {
  int evidence = 0;
  for (const auto& b : bodies) {
    if (const auto it = s.touch_evidence.find(b); it != s.touch_evidence.end())
      evidence |= it->second;
  }
  return evidence;
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

void CheckHold(const std::vector<StepState>& states, Phase phase, const LogHeader& header, int hand,
               bool touches_known, const RuleConfig& config, Verdict* verdict) {
  const char* name = phase == Phase::kHoldInitial ? "initial" : "final";
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (states[i].phase == phase) idx.push_back(i);
  }
  if (idx.empty()) {
    const double t = states.empty() ? 0.0 : states.back().t_s;
    verdict->violations.push_back({kRuleHold,
                                   t,
                                   t,
                                   {},
                                   std::string("no ") + name + " hold was recorded",
                                   EvidenceName(kEvidencePoses)});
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
                                   std::string("the ") + name + " hold lasted " +
                                       FormatNumber(duration, 3) + " s, less than the " +
                                       FormatNumber(config.hold_s, 3) + " s of the rule set " +
                                       config.name,
                                   EvidenceName(kEvidencePoses)});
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
    others.Step(s.t_s, !foreign.empty(), foreign, EvidenceOf(s, foreign));
    released.Step(s.t_s, !TouchedBy(s, hand), {}, s.apart_evidence);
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
  // Without contacts or shapes the log cannot say who touched the object, only how the hand
  // moved on it.
  if (!touches_known) {
    others = Intervals();
    released = Intervals();
  }
  for (const auto& span : others.spans()) {
    verdict->violations.push_back({kRuleHold, span.start, span.end, span.bodies,
                                   std::string("during the ") + name + " hold the object touched " +
                                       Join(span.bodies) + ", not only the manipulating hand",
                                   EvidenceName(span.evidence)});
  }
  for (const auto& span : released.spans()) {
    verdict->violations.push_back({kRuleHold,
                                   span.start,
                                   span.end,
                                   {},
                                   std::string("during the ") + name +
                                       " hold the object was not in hand " + std::to_string(hand) +
                                       "'s grasp",
                                   EvidenceName(span.evidence)});
  }
  const auto& drifts = drift.spans();
  if (!drifts.empty()) {
    verdict->violations.push_back(
        {kRuleHold,
         drifts.front().start,
         drifts.back().end,
         {},
         std::string("during the ") + name + " hold the hand moved " + FormatNumber(worst_mm, 3) +
             " mm and " + FormatNumber(worst_deg, 3) + " degrees relative to the object (limits " +
             FormatNumber(config.hold_position_tolerance_m * 1000, 3) + " mm, " +
             FormatNumber(config.hold_orientation_tolerance_rad * 180 / 3.14159265358979, 3) +
             " degrees)",
         EvidenceName(kEvidencePoses)});
  }
  if (!poses_seen) {
    verdict->violations.push_back({kRuleHold,
                                   t0,
                                   t_next,
                                   {},
                                   std::string("the ") + name +
                                       " hold cannot be checked: the log has no poses of the "
                                       "object and of hand " +
                                       std::to_string(hand) + " during it",
                                   EvidenceName(kEvidencePoses)});
  }
}

// Stretches in which no hand holds the object after the initial hold: tossed and caught
// (allowed), landed on a support (R-toss), released onto a support and picked up again
// (R-regrasp: a pad left grazing it does not hold it), or gone (dropped).
void CheckReleases(const std::vector<StepState>& states, const RuleConfig& config,
                   Verdict* verdict) {
  std::size_t i = 0;
  auto in_play = [&](std::size_t k) {
    return states[k].phase == Phase::kExecute || states[k].phase == Phase::kHoldFinal;
  };
  while (i < states.size()) {
    if (!in_play(i) || HeldByRobot(states[i], config)) {
      ++i;
      continue;
    }
    const std::size_t start = i;
    std::set<std::string> supports;
    std::optional<double> first_support;
    int evidence = 0;
    while (i < states.size() && in_play(i) && !HeldByRobot(states[i], config)) {
      if (!states[i].supports.empty() && !first_support) first_support = states[i].t_s;
      evidence |= states[i].apart_evidence | EvidenceOf(states[i], states[i].supports);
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
           "the object left the hand and landed on " + Join(bodies) + " before it was caught",
           EvidenceName(evidence)});
    } else if (!supports.empty() && regained && t_end - t_start >= config.regrasp_min_s) {
      verdict->violations.push_back(
          {kRuleRegrasp, t_start, t_end, bodies,
           "the object rested on " + Join(bodies) +
               " with no hand holding it and was grasped again (pick-and-place)",
           EvidenceName(evidence)});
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
      const bool squeezing = Pinches(contacts, config);
      std::set<std::string> bodies;
      for (const auto& c : contacts) bodies.insert(c.b);
      const bool carried_alone = !TouchedBy(s, hand);
      const int evidence = EvidenceOf(s, bodies);
      squeeze[k].Step(s.t_s, squeezing, bodies, evidence);
      alone[k].Step(s.t_s, carried_alone && !squeezing, bodies, evidence | s.apart_evidence);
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
                                         Join(span.bodies),
                                     EvidenceName(span.evidence)});
    }
  }
  for (auto& [k, intervals] : alone) {
    for (const auto& span : intervals.spans()) {
      verdict->violations.push_back(
          {kRuleSecondHand, span.start, span.end, span.bodies,
           "hand " + std::to_string(k) + " alone carried the object (handover)",
           EvidenceName(span.evidence)});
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
      verdict->violations.push_back({kRuleIntervene,
                                     s.t_s,
                                     s.t_s,
                                     {},
                                     "an external force or intervention was logged",
                                     EvidenceName(kEvidenceLogged)});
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
        verdict->violations.push_back(
            {kRuleIntervene,
             last->t_s,
             s.t_s,
             {},
             "the object jumped " + FormatNumber(step.norm() * 1000, 3) + " mm and " +
                 FormatNumber(turn * 180 / 3.14159265358979, 3) + " degrees in " +
                 FormatNumber(dt * 1000, 3) + " ms, more than any modelled contact can move it",
             EvidenceName(kEvidencePoses)});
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

// What the contact rules can be judged on, and why not where they cannot (*missing). Without
// contacts, geometry decides only where it can see every body: each with a shape and a pose
// (fixed, or in some step).
int TouchEvidence(const LogHeader& header, const std::vector<LogStep>& steps, bool contacts_logged,
                  const LogGeometry* geometry, std::string* missing) {
  if (contacts_logged) return kEvidenceLogged | (geometry != nullptr ? kEvidenceGeometry : 0);
  if (geometry == nullptr) {
    *missing = "the log records no contacts and its bodies no shapes (a poses-only recording?)";
    return 0;
  }
  if (!geometry->object_has_shape()) {
    *missing = "the log records no contacts and the object no shape";
    return 0;
  }
  std::set<std::string> posed;
  for (const auto& step : steps) {
    for (const auto& [name, X] : step.X_WB) posed.insert(name);
  }
  std::string unseen;
  for (const auto& body : header.bodies) {
    const bool seen = body.X_WB_fixed || posed.count(body.name);
    if (body.role != BodyRole::kObject && (!geometry->Measures(body.name) || !seen))
      unseen += (unseen.empty() ? "" : ", ") + body.name;
  }
  if (!unseen.empty()) {
    *missing = "the log records no contacts, and no shape or no pose for " + unseen;
    return 0;
  }
  return kEvidenceGeometry;
}

}  // namespace

std::string EvidenceName(int evidence) {
  std::string out;
  const auto add = [&](int bit, const char* name) {
    if (evidence & bit) out += (out.empty() ? "" : " and ") + std::string(name);
  };
  add(kEvidenceLogged, "logged contacts");
  add(kEvidenceGeometry, "geometry");
  add(kEvidencePoses, "poses");
  return out.empty() ? "nothing" : out;
}

std::string Verdict::outcome() const {
  if (!violations.empty()) return "violation";
  if (!undecided.empty()) return "undecided";
  if (dropped_at_s) return "dropped";
  return "success";
}

Verdict CheckSteps(const LogHeader& header, const std::vector<LogStep>& steps,
                   const RuleConfig& config, const LogGeometry* geometry) {
  const bool contacts_logged =
      std::any_of(steps.begin(), steps.end(), [](const LogStep& s) { return !s.contacts.empty(); });
  Verdict verdict;
  std::string missing;
  const int touch_evidence = TouchEvidence(header, steps, contacts_logged, geometry, &missing);
  const bool touches_known = touch_evidence != 0;
  std::optional<GeometricCrossCheck> cross_check;
  if (geometry != nullptr && (contacts_logged || touches_known))
    cross_check.emplace(header, *geometry, config, contacts_logged);
  const std::vector<StepState> states =
      Summarise(header, steps, config, contacts_logged, cross_check ? &*cross_check : nullptr);
  verdict.rules = config.name;
  verdict.steps = static_cast<int>(steps.size());
  verdict.manipulating_hand = ManipulatingHand(states);
  verdict.contact_evidence = EvidenceName(touch_evidence);
  // Without contacts or shapes, the holds' drift and length and teleports are decided; what needs
  // to know who touched the object is not.
  if (!touches_known) {
    for (const char* rule : {"R-hold (who touched the object in the holds)", "R-regrasp", "R-toss",
                             "R-second-hand", "drops"}) {
      verdict.undecided.push_back(std::string(rule) + ": " + missing);
    }
  }
  CheckHold(states, Phase::kHoldInitial, header, verdict.manipulating_hand, touches_known, config,
            &verdict);
  if (touches_known) CheckReleases(states, config, &verdict);
  // A final hold is owed only by an object still in the robot's hands when it begins.
  const auto final_hold = std::find_if(states.begin(), states.end(), [](const StepState& s) {
    return s.phase == Phase::kHoldFinal;
  });
  if (!verdict.dropped_at_s ||
      (final_hold != states.end() && final_hold->t_s <= *verdict.dropped_at_s)) {
    CheckHold(states, Phase::kHoldFinal, header, verdict.manipulating_hand, touches_known, config,
              &verdict);
  }
  if (touches_known) {
    CheckSecondHand(states, verdict.manipulating_hand, config, &verdict);
    CheckPushes(states, &verdict);
  }
  CheckInterventions(states, config, &verdict);
  if (cross_check) cross_check->Report(&verdict);
  if (geometry != nullptr && touches_known && contacts_logged) {
    for (const auto& b : geometry->unmeasured())
      verdict.notes.push_back("geometry: no shape for " + b);
  }
  std::stable_sort(
      verdict.violations.begin(), verdict.violations.end(),
      [](const RuleViolation& a, const RuleViolation& b) { return a.t_start_s < b.t_start_s; });
  return verdict;
}

std::unique_ptr<LogGeometry> LoadLogGeometry(const LogHeader& header,
                                             const std::filesystem::path& log, std::string* why) {
  constexpr std::uintmax_t kMaxMeshBytes = std::uintmax_t(256) << 20;
  const std::filesystem::path dir = log.parent_path();
  bool any = false;
  for (const auto& body : header.bodies) {
    for (const auto& part : body.shape) {
      any = true;
      if (part.kind != ShapePart::Kind::kMesh) continue;
      std::filesystem::path file = part.mesh_file;
      if (file.is_relative()) file = dir / file;
      std::error_code ec;
      // Only a regular file of sane size: a log naming /dev/zero must not hang the checker.
      if (!std::filesystem::is_regular_file(file, ec) ||
          std::filesystem::file_size(file, ec) > kMaxMeshBytes || ec) {
        *why = "geometry not checked: the mesh of " + body.name + " (" + file.string() +
               ") is not a readable file of at most 256 MiB";
        return nullptr;
      }
    }
  }
  if (!any) return nullptr;
  try {
    return std::make_unique<LogGeometry>(header, log.string(), dir);
  } catch (const InputError& e) {
    *why = std::string("geometry not checked: ") + e.what();
    return nullptr;
  }
}

Verdict CheckLog(const std::filesystem::path& log, const RuleConfig& config) {
  LogReader reader(log);
  return CheckReader(reader, config, log);
}

Verdict CheckReader(LogReader& reader, const RuleConfig& config, const std::filesystem::path& log) {
  std::vector<LogStep> steps;
  LogStep step;
  while (reader.Next(&step)) steps.push_back(step);
  std::string why;
  const std::unique_ptr<LogGeometry> geometry = LoadLogGeometry(reader.header(), log, &why);
  Verdict verdict = CheckSteps(reader.header(), steps, config, geometry.get());
  if (!why.empty()) verdict.notes.push_back(why);
  verdict.truncated_line = reader.truncated_last_line();
  return verdict;
}

}  // namespace ihm::rules
