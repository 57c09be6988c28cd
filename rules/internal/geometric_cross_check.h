#pragma once
// The geometric cross-check of a log (docs/rules.md): what the bodies' shapes at the logged poses
// say of each step. Touches the log left out are added to the step as the rules see it; logged
// contacts between bodies that are apart, and overlaps no rigid bodies can have, are R-log.
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/log.h"
#include "rules/internal/step_state.h"
#include "rules/log_geometry.h"
#include "rules/rule_checker.h"
#include "rules/rule_config.h"

namespace ihm::rules::internal {

class GeometricCrossCheck {
 public:
  // `contacts_logged`: whether the log has contacts at all (else every touch is geometry's).
  GeometricCrossCheck(const LogHeader& header, const LogGeometry& geometry,
                      const RuleConfig& config, bool contacts_logged)
      : header_(header), geometry_(geometry), config_(config), contacts_logged_(contacts_logged) {}

  // Measures every body against the object in `step` and adds what geometry finds to *s.
  void Step(const LogStep& step, const std::string& object, StepState* s);
  // The R-log findings, and a note per body whose touches the log left out.
  void Report(Verdict* verdict);

 private:
  using NearByHand = std::map<int, std::vector<std::pair<const LogBody*, BodyGap>>>;
  // What one step tells of the object's contacts, whatever their force.
  struct Listed {
    std::set<std::string> bodies;
    std::set<int> hands;
  };

  // One body's gap in the step; its touches counted in *s, its pinch candidates in *near.
  void MeasureBody(const LogBody& body, const Pose& X_WB, const Listed& listed,
                   const std::string& object, StepState* s, NearByHand* near,
                   std::set<std::string>* unlogged);
  // The gap within `reach`; an overlap as deep as the reach (where the measure stops) measured
  // again, deeper, to see how deep it goes.
  std::optional<BodyGap> Measure(const std::string& body, const Pose& X_WO, const Pose& X_WB,
                                 double reach) const;
  // Two bodies of one hand, each within touch of the object on opposite sides and with the
  // gripper's force on (where the log gives it), hold it: the log's missing contacts are not
  // believed for that hand.
  void CountPinches(const LogStep& step, const NearByHand& near_by_hand, const std::string& object,
                    StepState* s, std::set<std::string>* unlogged) const;

  const LogHeader& header_;
  const LogGeometry& geometry_;
  const RuleConfig& config_;
  bool contacts_logged_;
  std::map<std::string, Intervals> apart_, deep_, unlogged_;
  std::map<std::string, double> worst_depth_;
};

}  // namespace ihm::rules::internal
