#include "strategies/dmg_strategy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/input_error.h"
#include "planning/dmg_task.h"
#include "planning/graph_cache.h"
#include "strategies/bimanual_strategy.h"
#include "strategies/internal/motion.h"
#include "strategies/internal/param_reader.h"
#include "strategies/pivot_strategy.h"
#include "strategies/push_strategy.h"
#include "strategies/toss_strategy.h"

namespace ihm::strategies {
namespace {

constexpr double kHandRadius_m = 0.1;  // the hand's own reach round its origin
constexpr double kClearance_m = 0.02;
constexpr double kTransferSpeed_m_s = 0.1;
constexpr double kMinTurn_rad = 2.0 * M_PI / 180.0;
constexpr double kMinSlide_m = 0.002;
// A push may turn the object further than alone, and beside the slide's line: the next move is a
// rotation that turns it back.
nlohmann::ordered_json PushParams() {
  return {{"max_turn_deg", 15.0}, {"check_support_line", false}};
}
// The two pushers, the fixture first.
std::vector<std::unique_ptr<Strategy>> Pushers() {
  std::vector<std::unique_ptr<Strategy>> pushers;
  pushers.push_back(PushStrategy::FromParams(PushParams(), "dmg"));
  pushers.push_back(BimanualStrategy::FromParams(PushParams(), "dmg"));
  return pushers;
}

std::string Describe(const planning::InHandStep& step) {
  char text[96];
  if (step.kind == planning::InHandStep::Kind::kRotate) {
    std::snprintf(text, sizeof text, "rotate %+.1f deg", step.angle_rad * 180.0 / M_PI);
  } else {
    std::snprintf(text, sizeof text, "translate %.2f cm", step.displacement_O.norm() * 100.0);
  }
  return text;
}

// The signed angle about `axis` from a to b, both projected onto the plane normal to it.
double AngleAbout(const Eigen::Vector3d& axis, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d pa = a - axis * axis.dot(a), pb = b - axis * axis.dot(b);
  return std::atan2(axis.dot(pa.cross(pb)), pa.dot(pb));
}

// What a move did to the grasp, as observed from its start to its end: the turn about the grasp
// axis, or the slide across it (", observed +38.2 deg"), so that a move that did nothing shows.
std::string Observed(const planning::InHandStep& step, const Pose& X_OH_before,
                     const Pose& X_OH_after) {
  const Eigen::Matrix3d R = X_OH_before.rotation().toRotationMatrix();
  char text[64];
  if (step.kind == planning::InHandStep::Kind::kRotate) {
    const double turn =
        AngleAbout(R.col(2), R.col(0), X_OH_after.rotation() * Eigen::Vector3d::UnitX());
    std::snprintf(text, sizeof text, ", observed %+.1f deg", turn * 180.0 / M_PI);
  } else {
    Eigen::Vector3d d = X_OH_after.translation() - X_OH_before.translation();
    d -= R.col(2) * R.col(2).dot(d);
    std::snprintf(text, sizeof text, ", observed %.2f cm", d.norm() * 100.0);
  }
  return text;
}

}  // namespace

std::unique_ptr<DmgStrategy> DmgStrategy::FromParams(const nlohmann::ordered_json& params,
                                                     const std::string& where) {
  internal::ParamReader read(params, where);
  Params p;
  p.area_size_m = read.Positive("area_size_m", p.area_size_m);
  p.max_turn_deg = read.Positive("max_turn_deg", p.max_turn_deg);
  const double steps = read.Positive("angle_steps", p.angle_steps);
  if (steps < 4 || steps > 360 || steps != std::floor(steps)) {
    throw InputError(where, "params.angle_steps", "must be a whole number from 4 to 360");
  }
  p.angle_steps = static_cast<int>(steps);
  p.cache_dir = read.OptionalString("cache_dir");  // null: $IHMBENCH_CACHE or ~/.cache/ihmbench
  read.Finish();
  auto strategy = std::make_unique<DmgStrategy>(p);
  strategy->parameters_ = read.values();
  return strategy;
}

std::optional<std::string> DmgStrategy::Plan(const PlanContext& context) {
  const Task& task = context.task;
  task_ = &task;
  meshes_ = &context.meshes;
  grip_force_n_ = context.grip_force_n;
  move_rng_.seed(context.rng());
  execution_plan_s_ = 0.0;
  if (!task.initial.X_OH) return "dmg needs the initial hand pose";
  if (!task.desired.X_OH && !task.desired.contact_region)
    return "dmg needs the desired hand pose or the desired contact region";
  planning::GraphOptions options;
  options.area_size_m = params_.area_size_m;
  options.angle_steps = params_.angle_steps;
  const std::filesystem::path cache =
      params_.cache_dir ? std::filesystem::path(*params_.cache_dir) : planning::DefaultCacheDir();
  // The scene's own gripper, as the robot's planner knows its hand.
  const planning::TaskPlan result =
      planning::PlanTask(task, {context.world.gripper(0), ""}, options, cache);
  offline_s_ = result.graph->offline_s;
  plan_ = result.plan;
  object_vertices_O_ = result.graph->graph.mesh().vertices;
  if (!plan_.found) return "no in-hand plan: " + plan_.reason;
  // The moves to execute: the plan's steps, rotations cut into turns of at most max_turn_deg
  // (a gravity pivot overshoots and slips on large swings).
  moves_.clear();
  skipped_.clear();
  Pose X_OH_before = *task.initial.X_OH;
  for (const planning::InHandStep& step : plan_.steps) {
    const int pieces =
        step.kind == planning::InHandStep::Kind::kRotate
            ? std::max(
                  1, static_cast<int>(std::ceil(
                         std::abs(step.angle_rad) / (params_.max_turn_deg * M_PI / 180.0) - 0.005)))
            : 1;
    // Moves finer than the executors resolve (the axis's drift along the surface, the last few
    // millimetres) are left out, and the report says so.
    const bool tiny = step.kind == planning::InHandStep::Kind::kRotate
                          ? std::abs(step.angle_rad) < kMinTurn_rad
                          : step.displacement_O.norm() < kMinSlide_m;
    if (tiny) {
      skipped_.push_back(Describe(step));
      X_OH_before = step.X_OH_after;
      continue;
    }
    for (int i = 1; i <= pieces; ++i) {
      planning::InHandStep piece = step;
      if (pieces > 1) {
        piece.angle_rad = step.angle_rad / pieces;
        piece.X_OH_after = Pose(
            step.X_OH_after.translation(),
            X_OH_before.rotation() * Eigen::Quaterniond(Eigen::AngleAxisd(
                                         step.angle_rad * i / pieces, Eigen::Vector3d::UnitZ())));
      }
      moves_.push_back(piece);
    }
    X_OH_before = step.X_OH_after;
  }
  move_ = 0;
  executed_.clear();
  stopped_.clear();
  finishing_ = false;
  transferring_ = false;
  if (moves_.empty()) return std::nullopt;
  // Whether a first rotation can be attempted at all (its executor plans again once the hand is
  // clear of the fixtures).
  if (moves_[0].kind == planning::InHandStep::Kind::kRotate) {
    if (auto why = ChooseExecutor(0, context.world, 0.0))
      return "move 1 (" + Describe(moves_[0]) + "): " + *why;
    executed_.clear();
  }
  if (auto why = StartMove(0, context.world, 0.0))
    return "move 1 (" + Describe(moves_[0]) + "): " + *why;
  return std::nullopt;
}

Pose DmgStrategy::ClearPose(const sim::WorldView& world) const {
  // A sphere round the hand that holds the object and the hand, raised until it clears every
  // fixture's bounding box and the room the other hands take.
  const Pose X_WH = world.hand_pose(0);
  const Pose X_OH = world.object_pose().inverse() * X_WH;
  double radius = kHandRadius_m;
  for (const auto& v : object_vertices_O_)
    radius = std::max(radius, (v - X_OH.translation()).norm());
  radius += kClearance_m;
  Eigen::Vector3d centre = X_WH.translation();
  std::vector<Eigen::AlignedBox3d> obstacles;
  for (const FixtureSpec& f : world.fixtures()) {
    Eigen::AlignedBox3d box;
    for (int i = 0; i < 8; ++i) {
      box.extend(f.X_WF * Eigen::Vector3d((i & 1 ? 0.5 : -0.5) * f.size_m.x(),
                                          (i & 2 ? 0.5 : -0.5) * f.size_m.y(),
                                          (i & 4 ? 0.5 : -0.5) * f.size_m.z()));
    }
    obstacles.push_back(box);
  }
  for (int hand = 1; hand < world.hand_count(); ++hand) {  // the other hands, as the room they take
    const Eigen::Vector3d p = world.hand_pose(hand).translation();
    obstacles.emplace_back(p - Eigen::Vector3d::Constant(kHandRadius_m),
                           p + Eigen::Vector3d::Constant(kHandRadius_m));
  }
  for (const Eigen::AlignedBox3d& box : obstacles) {
    const Eigen::Vector2d nearest =
        centre.head<2>().cwiseMax(box.min().head<2>()).cwiseMin(box.max().head<2>());
    const double off = (centre.head<2>() - nearest).norm();
    if (off >= radius) continue;
    centre.z() = std::max(centre.z(), box.max().z() + std::sqrt(radius * radius - off * off));
  }
  return Pose(centre, X_WH.rotation());
}

bool DmgStrategy::BeginTransfer(const sim::WorldView& world, double t_s) {
  const Pose clear = ClearPose(world);
  if ((clear.translation() - world.hand_pose(0).translation()).norm() <= 0.002) return false;
  executor_.reset();
  transfer_from_ = world.hand_pose(0);
  transfer_to_ = clear;
  transfer_start_s_ = t_s;
  transfer_s_ = std::max(
      0.5, (clear.translation() - transfer_from_.translation()).norm() / kTransferSpeed_m_s);
  transferring_ = true;
  return true;
}

std::optional<std::string> DmgStrategy::StartMove(std::size_t index, const sim::WorldView& world,
                                                  double t_s) {
  move_ = index;
  // Turns happen in the open: first up, clear of every fixture, if the hand is not already.
  if (moves_[index].kind == planning::InHandStep::Kind::kRotate && BeginTransfer(world, t_s))
    return std::nullopt;
  return ChooseExecutor(index, world, t_s);
}

std::optional<std::string> DmgStrategy::ChooseExecutor(std::size_t index,
                                                       const sim::WorldView& world, double t_s) {
  const planning::InHandStep& step = moves_[index];
  const Pose X_OH_now = world.object_pose().inverse() * world.hand_pose(0);
  move_task_ = *task_;
  move_task_.name = task_->name + " (move " + std::to_string(index + 1) + ")";
  move_task_.level = 1;
  move_task_.initial = GraspSpec{X_OH_now, {}, std::nullopt};
  const Eigen::Matrix3d R_now = X_OH_now.rotation().toRotationMatrix();
  const Eigen::Vector3d z_now = R_now.col(2);
  Pose X_OH_goal;
  std::vector<std::unique_ptr<Strategy>> candidates;
  if (step.kind == planning::InHandStep::Kind::kRotate) {
    // What is left to turn about the grasp axis as it is now, to the planned heading.
    const double turn =
        AngleAbout(z_now, R_now.col(0), step.X_OH_after.rotation() * Eigen::Vector3d::UnitX());
    X_OH_goal =
        X_OH_now * Pose(Eigen::Vector3d::Zero(),
                        Eigen::Quaterniond(Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ())));
    candidates.push_back(PivotStrategy::FromParams({}, "dmg"));
    candidates.push_back(TossStrategy::FromParams({}, "dmg"));
  } else {
    // What is left to slide, across the grasp axis as it is now.
    Eigen::Vector3d d = step.X_OH_after.translation() - X_OH_now.translation();
    d -= z_now * z_now.dot(d);
    X_OH_goal = Pose(X_OH_now.translation() + d, X_OH_now.rotation());
    candidates = Pushers();
  }
  move_task_.desired = GraspSpec{X_OH_goal, {}, std::nullopt};
  const PlanContext move_context{move_task_, world, grip_force_n_, *meshes_, move_rng_};
  const auto start = [&](std::unique_ptr<Strategy> executor, const std::string& note) {
    executor_ = std::move(executor);
    move_start_s_ = t_s;
    executed_.push_back(Describe(step) + " by " + executor_->name() + note);
  };
  std::string reasons;
  double reachable_m = 0.0;
  for (auto& candidate : candidates) {
    const std::optional<std::string> why = candidate->Plan(move_context);
    if (!why) {
      start(std::move(candidate), "");
      return std::nullopt;
    }
    reasons += (reasons.empty() ? "" : "; ") + candidate->name() + ": " + *why;
    if (const auto* push = dynamic_cast<const internal::SupportPush*>(candidate.get()))
      reachable_m = std::max(reachable_m, push->reachable_slide_m());
  }
  // A translation the hand cannot push all the way (it would meet the support first): push as
  // far as it can, and say so.
  const double wanted_m = (X_OH_goal.translation() - X_OH_now.translation()).norm();
  if (step.kind == planning::InHandStep::Kind::kTranslate && reachable_m > 0.002 &&
      reachable_m < wanted_m) {
    const double pushed_m = reachable_m - 0.001;
    move_task_.desired.X_OH =
        Pose(X_OH_now.translation() +
                 (X_OH_goal.translation() - X_OH_now.translation()) * (pushed_m / wanted_m),
             X_OH_now.rotation());
    for (std::unique_ptr<Strategy>& push : Pushers()) {
      if (!push->Plan(move_context)) {
        char note[128];
        std::snprintf(note, sizeof note, ", only %.2f of %.2f cm: the hand would meet the support",
                      pushed_m * 100, wanted_m * 100);
        start(std::move(push), note);
        return std::nullopt;
      }
    }
  }
  executor_.reset();
  return reasons;
}

bool DmgStrategy::Act(const Observation& now, CommandSink& commands) {
  const double t_s = now.t_s;
  if (transferring_) {
    const double s = (t_s - transfer_start_s_) / transfer_s_;
    commands.Command(0, {internal::Between(transfer_from_, transfer_to_, s), grip_force_n_});
    if (s < 1.0 + internal::kSettle_s / transfer_s_) return true;  // there, and settled
    transferring_ = false;
    if (finishing_) return false;
    if (auto why = PlanTimed([&] { return ChooseExecutor(move_, now.world, t_s); })) {
      stopped_ =
          "move " + std::to_string(move_ + 1) + " (" + Describe(moves_[move_]) + "): " + *why;
      return Finish(now.world, t_s);
    }
    return true;
  }
  if (!executor_) return false;
  if (executor_->Act({t_s - move_start_s_, now.world}, commands)) return true;
  executed_.back() += Observed(moves_[move_], *move_task_.initial.X_OH,
                               now.world.object_pose().inverse() * now.world.hand_pose(0));
  const std::size_t next = move_ + 1;
  if (next >= moves_.size()) return Finish(now.world, t_s);
  // StartMove makes move_ the next one.
  if (auto why = PlanTimed([&] { return StartMove(next, now.world, t_s); })) {
    stopped_ = "move " + std::to_string(next + 1) + " (" + Describe(moves_[next]) + "): " + *why;
    return Finish(now.world, t_s);
  }
  return true;
}

std::optional<std::string> DmgStrategy::PlanTimed(
    const std::function<std::optional<std::string>()>& plan) {
  const auto start = std::chrono::steady_clock::now();
  std::optional<std::string> why = plan();
  execution_plan_s_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return why;
}

bool DmgStrategy::Finish(const sim::WorldView& world, double t_s) {
  // The final hold is the hand's alone: the object is carried clear of the fixtures for it.
  executor_.reset();
  finishing_ = BeginTransfer(world, t_s);
  return finishing_;
}

nlohmann::ordered_json DmgStrategy::report() const {
  nlohmann::ordered_json planned = nlohmann::ordered_json::array();
  for (const auto& step : plan_.steps) planned.push_back(Describe(step));
  nlohmann::ordered_json j = {{"planned", planned}, {"executed", executed_}};
  if (!skipped_.empty()) j["skipped"] = skipped_;
  if (!stopped_.empty()) j["stopped"] = stopped_;
  return j;
}

}  // namespace ihm::strategies
