#pragma once
// "bimanual": the push of strategies/push_strategy.h with the second hand as the support, no
// fixture. While hand 0 lifts and turns the object, hand 1 comes below the point where the
// object's end will be, fingertips up and closed on nothing (its pads' front faces make a small
// top), on a planned way; it rises to just below the end, holds still while hand 0 lowers the
// object onto it, loosens and pushes, and goes back down once hand 0 grips again. It touches the
// object from one side only, never closing on it: the paper's rules allow a second hand that
// pushes. Its fingertips are narrower than a table, so hand 0 may pass beside them and slide
// closer to the object's end. It slides only (a turn needs a wide top to stand the object on).
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "strategies/internal/support_push.h"

namespace ihm::strategies {

class BimanualStrategy final : public internal::SupportPush {
 public:
  using Params = internal::PushParams;
  explicit BimanualStrategy(Params params) : SupportPush(params) {}
  static std::unique_ptr<BimanualStrategy> FromParams(const nlohmann::ordered_json& params,
                                                      const std::string& where);
  std::string name() const override { return "bimanual"; }

 private:
  bool TurnsOnSupport() const override { return false; }
  std::string PlanSupport(const PlanContext& context, const Geometry& geometry) override;
  bool SupportMayTip() const override { return false; }
  bool TouchesSupport(const sim::WorldView& world) const override;
  Stage AfterLift() const override { return Stage::kTurn; }
  void CommandSupport(CommandSink& commands, double in_stage) const override;
  // Where hand 1 holds its pushing finger: its left finger's outer face up, centred under p_W.
  Pose SecondHandUnder(const sim::WorldView& world, const Eigen::Vector3d& p_W) const;

  // Hand 1: where it starts, waits below the support point and pushes from, and its planned way
  // from the first to the second.
  Pose X_WH1_start_, X_WH1_below_, X_WH1_support_;
  std::vector<Pose> approach1_WH_;
};

}  // namespace ihm::strategies
