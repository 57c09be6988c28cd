#include "strategies/pivot_strategy.h"

#include <algorithm>
#include <cmath>

#include "core/format.h"
#include "core/input_error.h"
#include "strategies/internal/motion.h"
#include "strategies/internal/param_reader.h"
#include "strategies/motion_planner.h"

namespace ihm::strategies {
namespace {

constexpr double kGripLag_s = 0.010;       // from the grip command to the pads holding again
constexpr double kLoadedContact_n = 0.05;  // a finger contact carrying the object
constexpr int kFallingSteps = 5;           // in a row, for FallingOut: a swing's contacts flicker

Eigen::Vector3d PlanarDirection(const Eigen::Vector3d& v_H) {
  return Eigen::Vector3d(v_H.x(), v_H.y(), 0.0).normalized();
}

}  // namespace

std::unique_ptr<PivotStrategy> PivotStrategy::FromParams(const nlohmann::ordered_json& params,
                                                         const std::string& where) {
  internal::ParamReader read(params, where);
  Params p;
  p.reorient_s = read.Positive("reorient_s", p.reorient_s);
  p.loose_factor = read.Positive("loose_factor", p.loose_factor);
  p.tolerance_deg = read.Positive("tolerance_deg", p.tolerance_deg);
  p.max_swing_s = read.Positive("max_swing_s", p.max_swing_s);
  p.min_lever_m = read.Positive("min_lever_m", p.min_lever_m);
  p.max_swing_deg = read.Positive("max_swing_deg", p.max_swing_deg);
  p.max_fall_m_s = read.Positive("max_fall_m_s", p.max_fall_m_s);
  p.max_turn_deg = read.Positive("max_turn_deg", p.max_turn_deg);
  p.swing_grip = read.Choice("swing_grip", p.swing_grip, {"weight", "load"});
  read.Finish();
  auto strategy = std::make_unique<PivotStrategy>(p);
  strategy->parameters_ = read.values();
  return strategy;
}

Pose PivotStrategy::LevelForSwing(const Pose& X_WH, const Pose& X_HO, double turn_rad) const {
  const Eigen::Vector3d lever_H = PlanarDirection(X_HO * com_O_);
  const Eigen::Vector3d down_H =
      Eigen::AngleAxisd(std::copysign(M_PI / 2, turn_rad), Eigen::Vector3d::UnitZ()) * lever_H;
  return Pose(X_WH.translation(), internal::HorizontalAxisWithDown(X_WH, down_H));
}

double PivotStrategy::TurnAboutZ(const Pose& X_HO_start, const Pose& X_HO_now) {
  const Eigen::Vector3d x =
      (X_HO_now.rotation() * X_HO_start.rotation().inverse()) * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

std::optional<std::string> PivotStrategy::Plan(const PlanContext& context) {
  const Task& task = context.task;
  std::string why;
  const std::optional<double> turn = internal::TurnAboutGraspAxis(task, &why);
  if (!turn) return why + "; pivoting keeps the contacts and turns about the grasp axis";
  const Pose& X_OH_i = *task.initial.X_OH;
  const double theta = *turn;
  if (std::abs(theta) > params_.max_turn_deg * kDeg + 1e-9) {
    return "a turn of " + FormatNumber(std::abs(theta) / kDeg) + " degrees is over max_turn_deg (" +
           FormatNumber(params_.max_turn_deg) +
           "): gravity turns the object about the pad contact that carries it, off the hand's "
           "axis, and the miss grows as "
           "2 sin(θ/2) times that offset";
  }
  target_turn_rad_ = -theta;  // the hand turns by θ relative to the object: the object by −θ

  // The centre of mass in the hand frame, and where it should hang when the turn is done.
  const TriangleMesh mesh_O =
      Transformed(*internal::ObjectMesh_M(context), task.object.X_MO.inverse());
  com_O_ = VolumeCentroid(mesh_O);
  const Eigen::Vector3d com_H = X_OH_i.inverse() * com_O_;
  const Eigen::Vector2d lever(com_H.x(), com_H.y());
  if (lever.norm() < params_.min_lever_m) {
    return "the centre of mass is " + FormatNumber(lever.norm() * 1000) +
           " mm from the grasp axis: too little for gravity to turn the object";
  }
  // In equal swings of at most max_swing_deg. Where "down" should be in the hand frame for the
  // first: a quarter turn ahead of the lever (so gravity pulls hardest at the start) for swings up
  // to 90°, the lever's end position beyond that.
  swings_left_ = std::max(
      1, static_cast<int>(
             std::ceil(std::abs(target_turn_rad_) / (params_.max_swing_deg * kDeg) - 1e-9)));
  swing_target_rad_ = target_turn_rad_ / swings_left_;
  swings_planned_ = swings_left_;
  swings_done_.clear();
  turned_rad_.reset();
  const Eigen::Vector3d lever_H = Eigen::Vector3d(lever.x(), lever.y(), 0.0).normalized();
  const double ahead = std::abs(swing_target_rad_) <= M_PI / 2
                           ? std::copysign(M_PI / 2, swing_target_rad_)
                           : swing_target_rad_;
  const Eigen::Vector3d down_H = Eigen::AngleAxisd(ahead, Eigen::Vector3d::UnitZ()) * lever_H;

  // Turn the hand so that its z axis is horizontal (keeping its heading) and down_H points down,
  // where the object can swing round the grasp axis clear of every fixture and other hand (its
  // swing as the square prism round the axis that holds it): in place if it can, else raised
  // until it can, on an OMPL-planned way there (strategies/motion_planner.h).
  const sim::WorldView& world = context.world;
  X_WH_start_ = world.hand_pose(0);
  const Eigen::Quaterniond R_WH_pivot = internal::HorizontalAxisWithDown(X_WH_start_, down_H);
  const TriangleMesh mesh_H = Transformed(mesh_O, X_OH_i.inverse());
  Eigen::AlignedBox3d object_H;
  for (const auto& v : mesh_H.vertices) object_H.extend(v);
  std::vector<Box> load_H = internal::HandBoxes(world.gripper(0), world.finger_width_m(0));
  std::vector<Box> swing_load_H = load_H;
  load_H.push_back({Pose::FromTranslation(object_H.center()), object_H.sizes()});
  swing_load_H.push_back(internal::SwingBox(mesh_H));
  const std::vector<Box> obstacles_W = internal::ObstacleBoxes(world);
  constexpr double kSwingClearance_m = 0.01;
  // Clear for every swing: between swings the hand turns about its grasp axis by about a swing.
  const auto swings_clear = [&](const Pose& X_WH) {
    for (int k = 0; k < swings_left_; ++k) {
      const Pose X_WH_k = X_WH * Pose(Eigen::Vector3d::Zero(),
                                      Eigen::Quaterniond(Eigen::AngleAxisd(
                                          -k * swing_target_rad_, Eigen::Vector3d::UnitZ())));
      if (LoadCollides(X_WH_k, swing_load_H, obstacles_W, kSwingClearance_m)) return false;
    }
    return true;
  };
  std::optional<Pose> swing_pose;
  for (double up = 0.0; up <= 0.4 && !swing_pose; up += 0.02) {
    const Pose candidate(X_WH_start_.translation() + Eigen::Vector3d(0, 0, up), R_WH_pivot);
    if (swings_clear(candidate)) swing_pose = candidate;
  }
  if (!swing_pose) return "no room to swing the object within 40 cm above it";
  X_WH_pivot_ = *swing_pose;
  MotionPlanOptions options;
  options.clearance_m = kSwingClearance_m / 2;
  options.seed = context.rng();
  const MotionPlan way = PlanHandMotion(X_WH_start_, X_WH_pivot_, load_H, obstacles_W, options);
  if (!way.solved) return "no way to where the object can swing: " + way.why;
  approach_WH_ = way.waypoints_WH;
  approach_leg_ = 0;

  const double weight_n = task.object.mass_kg * world.gravity_W().norm();
  const double mu = std::max(task.object.friction, 0.05);
  grip_force_n_ = context.grip_force_n;
  loose_grip_n_ = std::min(context.grip_force_n, params_.loose_factor * weight_n / (2.0 * mu));
  grip_per_accel_n_ = params_.loose_factor * task.object.mass_kg / (2.0 * mu);
  lever_m_ = lever.norm();
  X_HO_start_ = X_OH_i.inverse();
  stage_ = Stage::kReorient;
  stage_start_s_ = 0.0;
  still_since_s_ = -1.0;
  return std::nullopt;
}

bool PivotStrategy::FallingOut(const sim::WorldView& world, const Pose& X_HO, double t_s) {
  const double dt = std::max(t_s - last_t_s_, 1e-6);
  // Where the object's point at the hand's axis went since the last step.
  const double speed = (X_HO * X_HO_last_.inverse()).translation().norm() / dt;
  X_HO_last_ = X_HO;
  bool loaded = false;
  for (const sim::ObjectTouch& touch : sim::ObjectTouches(world))
    loaded |= touch.is_finger() && touch.hand == 0 && touch.normal_force_n >= kLoadedContact_n;
  unloaded_steps_ = !loaded && speed > params_.max_fall_m_s ? unloaded_steps_ + 1 : 0;
  return unloaded_steps_ >= kFallingSteps;
}

void PivotStrategy::StartSwing(const Pose& X_HO, double t_s) {
  X_HO_start_ = X_HO_last_ = X_HO;
  unloaded_steps_ = 0;
  stage_ = Stage::kSwing;
  stage_start_s_ = t_s;
  last_turn_rad_ = 0.0;
  last_t_s_ = t_s;
  still_since_s_ = -1.0;
}

// One step of a swing: the loosened grip (grown with the swing's pull for "load"), and the regrip
// when the turn, led by the grip's lag, reaches its aim, the swing stops or runs out of time, or
// the object falls out rather than swings.
bool PivotStrategy::SwingStep(const sim::WorldView& world, CommandSink& commands, const Pose& X_HO,
                              double t_s) {
  if (FallingOut(world, X_HO, t_s)) {
    // Grip at once: the turn stops short, but the object stays in the hand.
    swings_done_.push_back({swing_target_rad_, TurnAboutZ(X_HO_start_, X_HO), t_s - stage_start_s_,
                            "falling out: no pad carried the object as it moved"});
    stage_ = Stage::kRegrip;
    stage_start_s_ = t_s;
    commands.Command(0, {X_WH_pivot_, grip_force_n_});
    return true;
  }
  const double turned = TurnAboutZ(X_HO_start_, X_HO);
  // Close early by what the swing turns while the pads take hold.
  const double dt_step = std::max(t_s - last_t_s_, 1e-6);
  const double rate = (turned - last_turn_rad_) / dt_step;
  double grip_n = loose_grip_n_;
  if (params_.swing_grip == "load") {
    grip_n = std::min(grip_force_n_, loose_grip_n_ + grip_per_accel_n_ * rate * rate * lever_m_);
  }
  commands.Command(0, {X_WH_pivot_, grip_n});
  const double lead = rate * kGripLag_s;
  const bool reached =
      std::abs(turned + lead - swing_target_rad_) < params_.tolerance_deg * kDeg ||
      (turned + lead - swing_target_rad_) * (swing_target_rad_ < 0 ? -1.0 : 1.0) > 0.0;
  // Settled: turning slower than 0.5°/s for 0.2 s, after the swing had 0.5 s to start.
  last_t_s_ = t_s;
  if (std::abs(rate) < 0.5 * kDeg) {
    if (still_since_s_ < 0) still_since_s_ = t_s;
  } else {
    still_since_s_ = -1.0;
  }
  last_turn_rad_ = turned;
  const bool settled =
      still_since_s_ >= 0 && t_s - still_since_s_ > 0.2 && t_s - stage_start_s_ > 0.5;
  if (reached || settled || t_s - stage_start_s_ > params_.max_swing_s) {
    swings_done_.push_back({swing_target_rad_, turned, t_s - stage_start_s_,
                            reached   ? "reached its aim"
                            : settled ? "stopped turning short of its aim"
                                      : "ran out of time (max_swing_s)"});
    stage_ = Stage::kRegrip;
    stage_start_s_ = t_s;
  }
  return true;
}

// Gripped again: level for the next swing, aiming at what is left of the turn, or (the last one
// done) turn so the object hangs below the grasp axis.
bool PivotStrategy::RegripStep(CommandSink& commands, const Pose& X_HO, double t_s) {
  commands.Command(0, {X_WH_pivot_, grip_force_n_});
  if (t_s - stage_start_s_ > internal::kSettle_s && swings_left_ > 1) {
    // Held again, with swings to go: level for the next, aiming at what is left of the turn.
    --swings_left_;
    swing_target_rad_ = (target_turn_rad_ - TurnAboutZ(X_HO_first_, X_HO)) / swings_left_;
    X_WH_next_ = LevelForSwing(X_WH_pivot_, X_HO, swing_target_rad_);
    stage_ = Stage::kNextSwing;
    stage_start_s_ = t_s;
  } else if (t_s - stage_start_s_ > internal::kSettle_s) {
    // Held again: turn so the object hangs below the grasp axis, where its weight puts no
    // torque on the pads for the final hold.
    turned_rad_ = TurnAboutZ(X_HO_first_, X_HO);
    X_WH_hang_ = Pose(X_WH_pivot_.translation(),
                      internal::HorizontalAxisWithBelow(X_WH_pivot_, X_HO * com_O_));
    stage_ = Stage::kHang;
    stage_start_s_ = t_s;
  }
  return true;
}

bool PivotStrategy::Act(const Observation& now, CommandSink& commands) {
  const sim::WorldView& world = now.world;
  const double t_s = now.t_s;
  const Pose X_HO = world.hand_pose(0).inverse() * world.object_pose();
  switch (stage_) {
    case Stage::kReorient: {
      // Along the planned way, each leg in reorient_s or at up to 10 cm/s, at rest at each
      // waypoint.
      const Pose& from = approach_WH_[approach_leg_];
      const Pose& to = approach_WH_[approach_leg_ + 1];
      const double leg_s =
          std::max(params_.reorient_s, (to.translation() - from.translation()).norm() / 0.1);
      commands.Command(
          0, {internal::Between(from, to, (t_s - stage_start_s_) / leg_s), grip_force_n_});
      if (t_s - stage_start_s_ >= leg_s && approach_leg_ + 2 < approach_WH_.size()) {
        ++approach_leg_;
        stage_start_s_ = t_s;
      } else if (t_s - stage_start_s_ >= leg_s + internal::kSettle_s) {  // and let it settle
        X_HO_first_ = X_HO;
        StartSwing(X_HO, t_s);
      }
      return true;
    }
    case Stage::kSwing:
      return SwingStep(world, commands, X_HO, t_s);
    case Stage::kRegrip:
      return RegripStep(commands, X_HO, t_s);
    case Stage::kNextSwing: {
      const double smooth = internal::Smooth((t_s - stage_start_s_) / params_.reorient_s);
      commands.Command(0, {Pose(X_WH_pivot_.translation(),
                                X_WH_pivot_.rotation().slerp(smooth, X_WH_next_.rotation())),
                           grip_force_n_});
      if (t_s - stage_start_s_ > params_.reorient_s + internal::kSettle_s) {
        X_WH_pivot_ = X_WH_next_;
        StartSwing(X_HO, t_s);
      }
      return true;
    }
    case Stage::kHang: {
      const double smooth = internal::Smooth((t_s - stage_start_s_) / params_.reorient_s);
      commands.Command(0, {Pose(X_WH_pivot_.translation(),
                                X_WH_pivot_.rotation().slerp(smooth, X_WH_hang_.rotation())),
                           grip_force_n_});
      if (t_s - stage_start_s_ > params_.reorient_s + internal::kSettle_s) stage_ = Stage::kDone;
      return true;
    }
    case Stage::kDone:
      return false;
  }
  return false;
}

nlohmann::ordered_json PivotStrategy::report() const {
  // The hand's turn in the object is the object's in the hand, negated: the task's θ.
  nlohmann::ordered_json swings = nlohmann::ordered_json::array();
  for (const SwingDone& s : swings_done_) {
    swings.push_back({{"aimed_deg", -s.aimed_rad / kDeg},
                      {"turned_deg", -s.turned_rad / kDeg},
                      {"duration_s", s.duration_s},
                      {"stopped", s.stopped}});
  }
  nlohmann::ordered_json j = {{"planned_turn_deg", -target_turn_rad_ / kDeg},
                              {"planned_swings", swings_planned_},
                              {"lever_m", lever_m_},
                              {"loose_grip_n", loose_grip_n_},
                              {"swings", swings}};
  j["turned_deg"] = turned_rad_ ? nlohmann::ordered_json(-*turned_rad_ / kDeg) : nullptr;
  return j;
}

}  // namespace ihm::strategies
