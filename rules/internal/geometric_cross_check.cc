#include "rules/internal/geometric_cross_check.h"

#include <algorithm>

#include "core/format.h"

namespace ihm::rules::internal {
namespace {

LogContact AsContact(const std::string& object, const LogBody& body, const BodyGap& gap) {
  return {object, body.name, gap.point_W, gap.normal_W, 0.0};
}

}  // namespace

void GeometricCrossCheck::Step(const LogStep& step, const std::string& object, StepState* s) {
  if (!s->X_WO) return;
  s->apart_evidence |= kEvidenceGeometry;
  Listed listed;
  for (const auto& c : step.contacts) {
    if (c.a != object && c.b != object) continue;
    const LogBody* body = header_.FindBody(c.a == object ? c.b : c.a);
    listed.bodies.insert(body->name);
    if (body->role == BodyRole::kHand) listed.hands.insert(body->hand);
  }
  NearByHand near_by_hand;
  std::vector<std::string> measured;
  std::set<std::string> unlogged;  // touches counted where the log lists none
  for (const LogBody& body : header_.bodies) {
    if (body.role == BodyRole::kObject || !geometry_.Measures(body.name)) continue;
    const auto pose = step.X_WB.find(body.name);
    if (pose == step.X_WB.end() && !body.X_WB_fixed) continue;
    measured.push_back(body.name);
    MeasureBody(body, pose != step.X_WB.end() ? pose->second : *body.X_WB_fixed, listed, object, s,
                &near_by_hand, &unlogged);
  }
  CountPinches(step, near_by_hand, object, s, &unlogged);
  // Pads closing on the object at setup come within touch before the engine's contact.
  for (const auto& name : measured)
    unlogged_[name].Step(s->t_s, s->phase != Phase::kSetup && unlogged.count(name) > 0);
}

void GeometricCrossCheck::MeasureBody(const LogBody& body, const Pose& X_WB, const Listed& listed,
                                      const std::string& object, StepState* s, NearByHand* near,
                                      std::set<std::string>* unlogged) {
  const bool counted = s->touch_evidence.count(body.name) > 0;
  auto gap = Measure(body.name, *s->X_WO, X_WB, config_.geometry_touch_m);
  if (counted && !gap) gap = Measure(body.name, *s->X_WO, X_WB, config_.geometry_apart_m);
  apart_[body.name].Step(s->t_s, counted && !gap, {body.name}, kEvidenceLogged | kEvidenceGeometry);
  const double depth = gap ? -gap->gap_m : 0.0;
  if (depth > config_.geometry_penetration_m)
    worst_depth_[body.name] = std::max(worst_depth_[body.name], depth);
  deep_[body.name].Step(s->t_s, depth > config_.geometry_penetration_m, {body.name},
                        kEvidenceGeometry);
  if (counted) {
    if (gap) s->touch_evidence[body.name] |= kEvidenceGeometry;
    return;
  }
  const bool touches = gap && (contacts_logged_ ? depth > config_.geometry_overlap_m
                                                : gap->gap_m <= config_.geometry_touch_m);
  const bool unlisted = !listed.bodies.count(body.name);
  if (touches && unlisted) {
    CountTouch(body, AsContact(object, body, *gap), kEvidenceGeometry, s);
    if (contacts_logged_) unlogged->insert(body.name);
  }
  if (!touches && gap && gap->gap_m <= config_.geometry_touch_m && body.role == BodyRole::kHand &&
      !listed.hands.count(body.hand))
    (*near)[body.hand].emplace_back(&body, *gap);
}

void GeometricCrossCheck::Report(Verdict* verdict) {
  for (auto& [body, intervals] : apart_) {
    for (const auto& span : intervals.spans()) {
      verdict->violations.push_back(
          {kRuleLog, span.start, span.end, span.bodies,
           "the log lists a contact of the object with " + body + " while its poses hold them " +
               "more than " + FormatNumber(config_.geometry_apart_m * 1000, 3) + " mm apart",
           EvidenceName(span.evidence)});
    }
  }
  for (auto& [body, intervals] : deep_) {
    for (const auto& span : intervals.spans()) {
      verdict->violations.push_back(
          {kRuleLog, span.start, span.end, span.bodies,
           "the object overlaps " + body + " by at least " +
               FormatNumber(worst_depth_[body] * 1000, 3) + " mm, deeper than rigid bodies can (" +
               FormatNumber(config_.geometry_penetration_m * 1000, 3) + " mm)",
           EvidenceName(span.evidence)});
    }
  }
  for (auto& [body, intervals] : unlogged_) {
    for (const auto& span : intervals.spans()) {
      verdict->notes.push_back("geometry: " + body + " touches the object at " +
                               FormatNumber(span.start, 3) + "-" + FormatNumber(span.end, 3) +
                               " s, where the log lists no contact (counted)");
    }
  }
}

std::optional<BodyGap> GeometricCrossCheck::Measure(const std::string& body, const Pose& X_WO,
                                                    const Pose& X_WB, double reach) const {
  auto gap = geometry_.Gap(body, X_WO, X_WB, reach);
  const double deep_reach = 2 * config_.geometry_penetration_m;
  if (gap && gap->gap_m <= -0.999 * reach && reach < deep_reach)
    gap = geometry_.Gap(body, X_WO, X_WB, deep_reach);
  return gap;
}

void GeometricCrossCheck::CountPinches(const LogStep& step, const NearByHand& near_by_hand,
                                       const std::string& object, StepState* s,
                                       std::set<std::string>* unlogged) const {
  for (const auto& [hand, near] : near_by_hand) {
    // Pads near the object with no force behind them (a grip let go) do not hold it.
    const bool let_go = std::any_of(step.grippers.begin(), step.grippers.end(),
                                    [&, k = hand](const GripperState& g) {
                                      return g.hand == k && g.force_n <= config_.contact_force_n;
                                    });
    if (let_go) continue;
    bool pinch = false;
    for (std::size_t a = 0; a < near.size(); ++a) {
      for (std::size_t b = a + 1; b < near.size(); ++b)
        pinch |= near[a].second.normal_W.dot(near[b].second.normal_W) < config_.squeeze_normal_cos;
    }
    if (!pinch) continue;
    for (const auto& [body, gap] : near) {
      CountTouch(*body, AsContact(object, *body, gap), kEvidenceGeometry, s);
      unlogged->insert(body->name);
    }
  }
}

}  // namespace ihm::rules::internal
