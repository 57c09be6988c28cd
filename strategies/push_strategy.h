#pragma once
// Pushing against the environment (the paper's extrinsic dexterity, allowed by its rules while
// the hand keeps contact): to slide the grasp by d, the hand turns the grasped object so that the
// slide direction points at a fixture's face, sets the object's end on it, loosens the grip and
// pushes on by d — the fixture holds the object while the pads slide over it — then grips again
// and backs off for the final hold. The face is a table's, ledge's or floor's top (pushed down),
// a peg's top (the hand may pass beside it), or a wall's side (pushed sideways, the closing axis
// vertical so that the lower pad carries the weight). The change must be a translation of the
// grasp whose direction leaves the fingers short of the object's far end.
// A turn of the grasp by θ about its axis is pushed the same way, but once the object stands on
// the support the hand turns about its grasp axis instead: the support's friction holds the
// object while the loosened pads turn about it.
// What it shares with bimanual (the geometry, the stages): strategies/internal/support_push.h.
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "strategies/internal/support_push.h"

namespace ihm::strategies {

class PushStrategy final : public internal::SupportPush {
 public:
  struct Params : internal::PushParams {
    // The fixture to push against, by name; empty: the wide tops below the object (highest
    // first), then the walls facing it (nearest first), then the narrow tops, the first that can
    // carry the push and has a way there.
    std::string fixture;
  };
  explicit PushStrategy(Params params) : SupportPush(params), fixture_(params.fixture) {}
  static std::unique_ptr<PushStrategy> FromParams(const nlohmann::ordered_json& params,
                                                  const std::string& where);
  std::string name() const override { return "push"; }

 private:
  bool TurnsOnSupport() const override { return true; }
  std::string PlanSupport(const PlanContext& context, const Geometry& geometry) override;
  bool SupportMayTip() const override { return support_may_tip_; }
  bool TouchesSupport(const sim::WorldView& world) const override;
  Stage AfterLift() const override { return Stage::kTravel; }
  // Plans travel_WH_ from the lifted hand to above the support (OMPL, strategies/motion_planner.h);
  // returns why there is none, or "".
  std::string PlanTravel(const sim::WorldView& world, const TriangleMesh& mesh_H,
                         const Eigen::Vector3d& down_H, std::uint64_t seed);

  std::string fixture_;           // params.fixture
  int support_fixture_ = -1;      // the fixture pushed against, by index in the scene
  bool support_may_tip_ = false;  // a wall or a narrow top
};

}  // namespace ihm::strategies
