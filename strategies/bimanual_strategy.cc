#include "strategies/bimanual_strategy.h"

#include "core/input_error.h"
#include "strategies/internal/motion.h"
#include "strategies/internal/param_reader.h"
#include "strategies/motion_planner.h"

namespace ihm::strategies {

std::unique_ptr<BimanualStrategy> BimanualStrategy::FromParams(const nlohmann::ordered_json& params,
                                                               const std::string& where) {
  internal::ParamReader read(params, where);
  const Params p = internal::ReadPushParams(read, where);
  if (params.is_object() && params.contains("fixture")) {
    throw InputError(where, "params.fixture",
                     "bimanual pushes against the second hand, not a fixture");
  }
  read.Finish();
  auto strategy = std::make_unique<BimanualStrategy>(p);
  strategy->parameters_ = read.values();
  return strategy;
}

std::string BimanualStrategy::PlanSupport(const PlanContext& context, const Geometry& g) {
  const sim::WorldView& world = context.world;
  // The support is hand 1's fingertips, raised under the object's low end where it is.
  if (world.hand_count() < 2)
    return "bimanual pushing needs a second hand in the scene (scenes/two_hands.json)";
  push_W_ = -Eigen::Vector3d::UnitZ();
  const Eigen::Quaterniond R_WH_push =
      internal::HorizontalAxisWithDown(X_WH_start_, g.down_in_plane);
  slide_W_ = R_WH_push * g.slide_in_plane;
  LiftAndTurn(R_WH_push);
  X_WH_above_ = X_WH_turned_;
  const Eigen::Vector3d low_W = X_WH_turned_ * g.low_H;
  const double support_top_z = low_W.z() - params_.clearance_m;
  support_level_m_ = -support_top_z;
  X_WH1_start_ = world.hand_pose(1);
  X_WH1_support_ = SecondHandUnder(world, Eigen::Vector3d(low_W.x(), low_W.y(), support_top_z));
  X_WH1_below_ =
      Pose(X_WH1_support_.translation() - Eigen::Vector3d(0, 0, 0.06), X_WH1_support_.rotation());
  support_name_ = "hand1";
  if (std::string why = TurnsInPads(context.task, g, world.gripper(1).pad_friction); !why.empty())
    return why;
  // Its way there, while hand 0 lifts and turns: clear of the fixtures and of hand 0 with the
  // object where they will be when it arrives (OMPL where the straight way is not). Where they
  // start and pass is not checked: the goal lies under the turned object, where the unturned
  // one may have been.
  std::vector<Box> obstacles_W = internal::FixtureBoxes(world.fixtures());
  std::vector<Box> load0_H = internal::HandBoxes(*g.gripper, g.width_m);
  Eigen::AlignedBox3d object_H;
  for (const auto& v : g.mesh_H.vertices) object_H.extend(v);
  load0_H.push_back({Pose::FromTranslation(object_H.center()), object_H.sizes()});
  for (const Box& b : load0_H) obstacles_W.push_back({X_WH_turned_ * b.X_FB, b.size_m});
  MotionPlanOptions options;
  options.clearance_m = params_.clearance_m / 2;
  options.seed = context.rng();
  const MotionPlan way1 = PlanHandMotion(
      X_WH1_start_, X_WH1_below_, internal::HandBoxes(world.gripper(1), 0.0), obstacles_W, options);
  if (!way1.solved) return "no way for the second hand to below the object: " + way1.why;
  approach1_WH_ = way1.waypoints_WH;
  if (!g.clears_support_plane) {
    std::vector<Box> hand1_W;
    for (const Box& b : internal::HandBoxes(world.gripper(1), 0.0))
      hand1_W.push_back({X_WH1_support_ * b.X_FB, b.size_m});
    if (!EndsClearOf(g, hand1_W)) return g.hand_meets_support + " (hand 1's fingers)";
    reachable_slide_m_ = slide_m_;
  }
  hand_passes_support_ = !g.clears_support_plane;
  return {};
}

// Under the object while hand 0 lifts and turns it, up to it while hand 0 waits, still while it
// pushes, and down and away once hand 0 grips again.
void BimanualStrategy::CommandSupport(CommandSink& commands, double in_stage) const {
  constexpr double kCloseOnNothing_n = 2.0;
  Pose X_WH1 = X_WH1_support_;
  if (stage_ == Stage::kLift)
    X_WH1 = internal::AlongWay(approach1_WH_, in_stage / (2 * params_.move_s));
  if (stage_ == Stage::kTurn)
    X_WH1 = internal::AlongWay(approach1_WH_, (in_stage + params_.move_s) / (2 * params_.move_s));
  if (stage_ == Stage::kCarry)
    X_WH1 = internal::Between(X_WH1_below_, X_WH1_support_, in_stage / params_.move_s);
  if (stage_ == Stage::kRaise || stage_ == Stage::kDone) {
    X_WH1 = internal::Between(X_WH1_support_, X_WH1_below_,
                              stage_ == Stage::kDone ? 1.0 : in_stage / params_.move_s);
  }
  commands.Command(1, {X_WH1, kCloseOnNothing_n});
}

bool BimanualStrategy::TouchesSupport(const sim::WorldView& world) const {
  double force = 0.0;
  for (const sim::ObjectTouch& touch : sim::ObjectTouches(world)) {
    if (touch.role == BodyRole::kHand && touch.hand == 1) force += touch.normal_force_n;
  }
  return force > 0.2;
}

Pose BimanualStrategy::SecondHandUnder(const sim::WorldView& world,
                                       const Eigen::Vector3d& p_W) const {
  // Fingertips up, closed on nothing: the two pads' front faces side by side make a flat top.
  const fixtures::GripperModel& m = world.gripper(1);
  Eigen::Vector3d side = p_W - world.hand_pose(1).translation();
  side.z() = 0.0;
  side = side.norm() > 1e-6 ? side.normalized() : Eigen::Vector3d::UnitX();
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d::UnitZ();  // approach: up
  R.col(2) = side;                      // closing axis: horizontal, towards the object
  R.col(1) = R.col(2).cross(R.col(0));
  const Eigen::Quaterniond R_WH1(R);
  return Pose(p_W - R_WH1 * Eigen::Vector3d(m.pad_size_m.x() / 2, 0, 0), R_WH1);
}

}  // namespace ihm::strategies
