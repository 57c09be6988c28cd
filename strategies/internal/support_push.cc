#include "strategies/internal/support_push.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "core/format.h"
#include "core/input_error.h"
#include "strategies/internal/motion.h"
#include "strategies/pivot_strategy.h"

namespace ihm::strategies::internal {
namespace {

constexpr double kPadHold_m = 0.003;  // the loosened pads' share against a push beside the line
// Loosened pads forced open by more than this within kWedgeWindow_s: the support wedges the
// object onto one pad (a curved banana), which it slips off a moment later; grip again now.
constexpr double kWedgeOpening_m = 0.001;
constexpr double kWedgeWindow_s = 0.1;

// The footprint of the object (in H) resting on a support along dir_H: the range along across_H
// of its points within 1 mm of its farthest along dir_H.
std::pair<double, double> FootprintAcross(const TriangleMesh& mesh_H, const Eigen::Vector3d& dir_H,
                                          const Eigen::Vector3d& across_H) {
  double reach = -std::numeric_limits<double>::infinity();
  for (const auto& v : mesh_H.vertices) reach = std::max(reach, v.dot(dir_H));
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& v : mesh_H.vertices) {
    if (v.dot(dir_H) < reach - 0.001) continue;
    lo = std::min(lo, v.dot(across_H));
    hi = std::max(hi, v.dot(across_H));
  }
  return {lo, hi};
}

// The direction in the pad plane of H that a slide along `slide_H` should point into the support:
// the slide turned about z by the tilt, within ±max_tilt, that best rests the object's end. The
// support pushes back along the slide, through the end's footprint (its points within 1 mm of the
// support): where the slide's line through the pads misses the footprint, the push turns the
// object in the loosened pads (a box resting on a corner turns until its face lies flat). Untilted
// where the line passes 5 mm inside the footprint; else, of the tilts that `leave_room`, the one
// that puts it deepest inside, if any puts it inside.
Eigen::Vector3d RestingDirection(const TriangleMesh& mesh_H, const Eigen::Vector3d& slide_H,
                                 double max_tilt_rad,
                                 const std::function<bool(const Eigen::Vector3d&)>& leave_room) {
  const Eigen::Vector3d across_H = Eigen::Vector3d::UnitZ().cross(slide_H);
  const auto inside_footprint = [&](const Eigen::Vector3d& dir) {
    const auto [lo, hi] = FootprintAcross(mesh_H, dir, across_H);
    return std::min(-lo, hi);  // > 0: the line lies that far inside
  };
  Eigen::Vector3d best_dir = slide_H;
  double best = inside_footprint(slide_H);
  if (best >= 0.005) return best_dir;
  constexpr double kStep_rad = 0.5 * kDeg;
  for (int k = 1; k * kStep_rad <= max_tilt_rad + 1e-9; ++k) {
    for (double sign : {1.0, -1.0}) {
      const Eigen::Vector3d dir =
          Eigen::AngleAxisd(sign * k * kStep_rad, Eigen::Vector3d::UnitZ()) * slide_H;
      if (!leave_room(dir)) continue;
      const double inside = inside_footprint(dir);
      if (inside > best + 1e-4) best = inside, best_dir = dir;
    }
  }
  return best > 0.0 ? best_dir : slide_H;  // no tilt puts the line inside: none helps
}

// How far the slide's line through the pads (along slide_H from H's origin) passes beside the
// footprint the object's end rests on, in the plane across the slide: the distance from the line
// to the convex hull of the object's points within 3 mm of its farthest along down_H (they take
// the support once the end settles). Zero where the line passes through it.
double FootprintOffLine(const TriangleMesh& mesh_H, const Eigen::Vector3d& down_H,
                        const Eigen::Vector3d& slide_H) {
  constexpr double kSettle_m = 0.003;
  const Eigen::Vector3d across_H = Eigen::Vector3d::UnitZ().cross(slide_H);
  double reach = -std::numeric_limits<double>::infinity();
  for (const auto& v : mesh_H.vertices) reach = std::max(reach, v.dot(down_H));
  std::vector<Eigen::Vector2d> points;
  for (const auto& v : mesh_H.vertices) {
    if (v.dot(down_H) >= reach - kSettle_m) points.emplace_back(v.dot(across_H), v.z());
  }
  // Andrew's monotone chain, counter-clockwise.
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (n >= 2 && cross(hull[n - 2], hull[n - 1], points[i]) <= 0) --n;
    hull[n++] = points[i];
  }
  for (std::size_t i = points.size() - 1, lower = n + 1; i-- > 0;) {
    while (n >= lower && cross(hull[n - 2], hull[n - 1], points[i]) <= 0) --n;
    hull[n++] = points[i];
  }
  hull.resize(n > 1 ? n - 1 : n);
  const Eigen::Vector2d line = Eigen::Vector2d::Zero();
  if (hull.size() >= 3) {
    bool inside = true;
    for (std::size_t i = 0; i < hull.size(); ++i)
      inside = inside && cross(hull[i], hull[(i + 1) % hull.size()], line) >= 0;
    if (inside) return 0.0;
  }
  double off = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()];
    const double t = (b - a).squaredNorm() > 0
                         ? std::clamp((line - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0)
                         : 0.0;
    off = std::min(off, (a + t * (b - a) - line).norm());
  }
  return off;
}

// The farthest of `points` along `dir`.
double ReachAlong(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& dir) {
  double reach = -std::numeric_limits<double>::infinity();
  for (const auto& p : points) reach = std::max(reach, p.dot(dir));
  return reach;
}

}  // namespace

PushParams ReadPushParams(ParamReader& read, const std::string& where) {
  PushParams p;
  p.lift_m = read.Positive("lift_m", p.lift_m);
  p.move_s = read.Positive("move_s", p.move_s);
  p.clearance_m = read.Positive("clearance_m", p.clearance_m);
  p.lower_speed_m_s = read.Positive("lower_speed_m_s", p.lower_speed_m_s);
  p.loose_fraction = read.Positive("loose_fraction", p.loose_fraction);
  p.tip_loose_fraction = read.Positive("tip_loose_fraction", p.tip_loose_fraction);
  p.push_speed_m_s = read.Positive("push_speed_m_s", p.push_speed_m_s);
  p.tolerance_m = read.Positive("tolerance_m", p.tolerance_m);
  p.margin_m = read.Positive("margin_m", p.margin_m);
  p.max_turn_deg = read.Positive("max_turn_deg", p.max_turn_deg);
  p.max_tilt_deg = read.NonNegative("max_tilt_deg", p.max_tilt_deg);
  if (p.max_tilt_deg >= 30.0)
    throw InputError(where, "params.max_tilt_deg",
                     "must be below 30 (the support's friction holds the tilt)");
  p.check_support_line = read.Bool("check_support_line", p.check_support_line);
  p.turn_speed_deg_s = read.Positive("turn_speed_deg_s", p.turn_speed_deg_s);
  p.turn_grip_fraction = read.Positive("turn_grip_fraction", p.turn_grip_fraction);
  p.turn_tolerance_deg = read.Positive("turn_tolerance_deg", p.turn_tolerance_deg);
  if (p.loose_fraction >= 1.0) throw InputError(where, "params.loose_fraction", "must be below 1");
  if (p.tip_loose_fraction >= 1.0)
    throw InputError(where, "params.tip_loose_fraction", "must be below 1");
  return p;
}

std::optional<std::string> SupportPush::Plan(const PlanContext& context) {
  if (const std::string why = PlanChange(context.task); !why.empty()) return why;
  const Geometry geometry = PlanGeometry(context);
  hand_passes_support_ = false;
  if (const std::string why = PlanSupport(context, geometry); !why.empty()) return why;
  const double weight_n = context.task.object.mass_kg * context.world.gravity_W().norm();
  grip_force_n_ = context.grip_force_n;
  loose_grip_n_ =
      std::max({2.0,
                (SupportMayTip() ? params_.tip_loose_fraction : params_.loose_fraction) *
                    context.grip_force_n,
                0.5 * weight_n});
  Enter(Stage::kLift, 0.0);
  return std::nullopt;
}

std::string SupportPush::PlanChange(const Task& task) {
  std::string why_not;
  const std::optional<Eigen::Vector3d> slide_H = SlideAlongPads(task, &why_not);
  turn_rad_ = 0.0;
  if (!slide_H) {
    // Against a table the support can hold the object while the hand turns about the grasp axis.
    std::string why_not_turn;
    const std::optional<double> turn =
        TurnsOnSupport() ? TurnAboutGraspAxis(task, &why_not_turn) : std::nullopt;
    if (!turn || std::abs(*turn) < 5 * kDeg) {
      return why_not + (TurnsOnSupport()
                            ? "; pushing slides the grasp along the pads, or turns it 5 degrees or "
                              "more about the grasp axis"
                            : "; pushing slides the grasp along the pads");
    }
    turn_rad_ = *turn;
  } else {
    slide_H_ = *slide_H;
  }
  return {};
}

// A slide: the direction that points into the support (the slide, tilted to rest the end
// across its line), how far object and hand reach along it, and how far the hand can push.
void SupportPush::AimSlide(const Pose& X_OH_i, Geometry& g) {
  const fixtures::GripperModel& gripper = *g.gripper;
  const TriangleMesh& mesh_H = g.mesh_H;
  const double width_m = g.width_m;
  Eigen::Vector3d& down_in_plane = g.down_in_plane;
  Eigen::Vector3d& slide_in_plane = g.slide_in_plane;
  double& object_reach = g.object_reach_m;
  double& hand_reach = g.hand_reach_m;
  std::string& hand_meets_support = g.hand_meets_support;
  slide_m_ = slide_H_.norm();
  slide_O_ = X_OH_i.rotation() * slide_H_ / slide_m_;
  slide_in_plane = Eigen::Vector3d(slide_H_.x(), slide_H_.y(), 0.0).normalized();
  const auto leaves_room = [&](const Eigen::Vector3d& dir) {
    return ReachAlong(mesh_H.vertices, dir) - fixtures::HandReachAlong(gripper, width_m, dir) -
               kSupportGap_m >=
           slide_m_;
  };
  down_in_plane =
      RestingDirection(mesh_H, slide_in_plane, params_.max_tilt_deg * kDeg, leaves_room);
  // The fingers must stay short of the object's far end along the slide, by more than the slide.
  object_reach = ReachAlong(mesh_H.vertices, down_in_plane);
  hand_reach = fixtures::HandReachAlong(gripper, width_m, down_in_plane);
  reachable_slide_m_ = object_reach - hand_reach - kSupportGap_m;
  const double short_of_end_m =
      object_reach - hand_reach;  // < 0: the hand reaches past the object's end
  hand_meets_support =
      (short_of_end_m >= 0.0 ? "the hand reaches within " + FormatNumber(short_of_end_m * 1000) +
                                   " mm of the object's end along the slide"
                             : "the hand reaches " + FormatNumber(-short_of_end_m * 1000) +
                                   " mm past the object's end along the slide") +
      "; sliding " + FormatNumber(slide_m_ * 1000) + " mm would put it on the support";
}

// A turn on the support: the object's end that stands on it while the hand turns by θ about z.
// In the hand frame the down direction turns by −θ, and the hand must stay above the support
// throughout. The loosened pads cannot keep the object from toppling, so it must stand: its
// centre of mass over the footprint (its points within 1 mm of the support) in the pad plane. Of
// 72 directions in that plane whose turn keeps the hand 5 mm above, the steadiest.
void SupportPush::AimTurn(const Pose& X_OH_i, Geometry& g) {
  const fixtures::GripperModel& gripper = *g.gripper;
  const TriangleMesh& mesh_H = g.mesh_H;
  const double width_m = g.width_m;
  Eigen::Vector3d& down_in_plane = g.down_in_plane;
  Eigen::Vector3d& slide_in_plane = g.slide_in_plane;
  double& object_reach = g.object_reach_m;
  double& hand_reach = g.hand_reach_m;
  std::string& hand_meets_support = g.hand_meets_support;
  slide_m_ = 0.0;
  const Eigen::Vector3d com_H = VolumeCentroid(mesh_H);
  com_O_ = X_OH_i * com_H;
  swing_load_H_ = HandBoxes(gripper, width_m);
  swing_load_H_.push_back(SwingBox(mesh_H));
  double best = -std::numeric_limits<double>::infinity(), best_steady = best;
  for (int k = 0; k < 72; ++k) {
    const double a = 2 * M_PI * k / 72;
    const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0.0),
        across(-std::sin(a), std::cos(a), 0.0);
    const double reach = ReachAlong(mesh_H.vertices, dir);
    double hand = -std::numeric_limits<double>::infinity();
    for (int j = 0; j <= 12; ++j) {
      hand = std::max(hand,
                      fixtures::HandReachAlong(
                          gripper, width_m,
                          Eigen::AngleAxisd(-turn_rad_ * j / 12, Eigen::Vector3d::UnitZ()) * dir));
    }
    const auto [lo, hi] = FootprintAcross(mesh_H, dir, across);
    const double steady = std::min(com_H.dot(across) - lo, hi - com_H.dot(across));
    const double clear = reach - hand;
    const bool better = clear >= kSupportGap_m + 0.002
                            ? (best < kSupportGap_m + 0.002 || steady > best_steady)
                            : clear > best;
    if (better)
      best = clear, best_steady = steady, down_in_plane = dir, object_reach = reach,
      hand_reach = hand;
  }
  slide_in_plane = down_in_plane;
  reachable_slide_m_ = best - kSupportGap_m;
  hand_meets_support = "turning by " + FormatNumber(turn_rad_ / kDeg) +
                       " degrees on a support, the hand would come within " +
                       FormatNumber(best * 1000) + " mm of it";
}

SupportPush::Geometry SupportPush::PlanGeometry(const PlanContext& context) {
  const Task& task = context.task;
  const sim::WorldView& world = context.world;
  const Pose& X_OH_i = *task.initial.X_OH;
  Geometry g;
  const fixtures::GripperModel& gripper = world.gripper(0);
  g.gripper = &gripper;
  g.mesh_H = Transformed(*ObjectMesh_M(context), X_OH_i.inverse() * task.object.X_MO.inverse());
  g.width_m = world.finger_width_m(0);
  if (turn_rad_ == 0.0) {
    AimSlide(X_OH_i, g);
  } else {
    AimTurn(X_OH_i, g);
  }
  // A table's top or a wall is as wide as the object's end: the hand must stay short of it. A
  // peg's top and the second hand's fingertips are narrower, and the hand may pass beside them
  // (checked below).
  g.clears_support_plane = slide_m_ <= reachable_slide_m_;
  X_WH_start_ = world.hand_pose(0);
  hand_reach_m_ = g.hand_reach_m;
  // The object's low end once turned, in H: of the points within 3 mm of its far end towards the
  // support, the one nearest the slide's line through the pads, so that the support's push passes
  // through the grasp and does not turn the object in the loosened grip.
  g.low_H = g.mesh_H.vertices.front();
  double low_off_axis = std::numeric_limits<double>::infinity();
  for (const auto& v : g.mesh_H.vertices) {
    if (v.dot(g.down_in_plane) < g.object_reach_m - 0.003) continue;
    const double off_axis = (v - v.dot(g.slide_in_plane) * g.slide_in_plane).norm();
    if (off_axis < low_off_axis) {
      low_off_axis = off_axis;
      g.low_H = v;
    }
  }
  // Pushed beside the slide's line, the object turns in the loosened pads unless the support's
  // friction holds its end, over the end's distance from the grasp at the end of the slide (the
  // pads hold little more: kPadHold_m). The banana's tip is 47–53 mm beside the line; a box's end
  // that settles flat on the support has the line through it.
  g.off_line_m =
      turn_rad_ == 0.0 ? FootprintOffLine(g.mesh_H, g.down_in_plane, g.slide_in_plane) : 0.0;
  return g;
}

void SupportPush::LiftAndTurn(const Eigen::Quaterniond& R_WH_push) {
  X_WH_lifted_ = Pose(X_WH_start_.translation() + Eigen::Vector3d(0, 0, params_.lift_m),
                      X_WH_start_.rotation());
  X_WH_turned_ = Pose(X_WH_lifted_.translation(), R_WH_push);
}

bool SupportPush::EndsClearOf(const Geometry& g, const std::vector<Box>& support_W) const {
  const Pose X_WH_end(X_WH_above_.translation() + slide_W_ * (params_.clearance_m + slide_m_),
                      X_WH_above_.rotation());
  return !LoadCollides(X_WH_end, HandBoxes(*g.gripper, g.width_m), support_W, kSupportGap_m);
}

std::string SupportPush::TurnsInPads(const Task& task, const Geometry& g,
                                     double support_friction) const {
  if (!params_.check_support_line || turn_rad_ != 0.0) return {};
  const double held_m =
      task.object.friction * support_friction * std::max(0.0, g.object_reach_m - slide_m_) +
      kPadHold_m;
  if (g.off_line_m <= held_m) return {};
  return "the support would push the object's end " + FormatNumber(g.off_line_m * 1000) +
         " mm beside the slide's line through the pads, where its friction holds " +
         FormatNumber(held_m * 1000) +
         " mm at the end of the slide: the object would turn in the loosened pads, not slide";
}

// One step of a turn on the support: the hand turns about its grasp axis at turn speed; the pads
// slip about the object, which the support's friction holds. Stops when it has turned θ in the
// hand (led by 20 ms of its rate), or slid 5 mm, or the hand has turned 20° past θ.
bool SupportPush::TurnStep(const sim::WorldView& world, CommandSink& commands, double t_s) {
  const double in_stage = t_s - stage_start_s_;
  const Pose X_OH_now = world.object_pose().inverse() * world.hand_pose(0);
  const double hand_turn =
      std::min(in_stage * params_.turn_speed_deg_s * kDeg, std::abs(turn_rad_) + 20 * kDeg);
  const Pose X_HO_start = Pose(s_OH_start_, R_OH_start_).inverse();
  const double turned =
      -PivotStrategy::TurnAboutZ(X_HO_start, X_OH_now.inverse()) * (turn_rad_ < 0 ? -1.0 : 1.0);
  const double rate = t_s > last_t_s_ ? (turned - last_turned_rad_) / (t_s - last_t_s_) : 0.0;
  last_turned_rad_ = turned;
  last_t_s_ = t_s;
  const bool slid = (X_OH_now.translation() - s_OH_start_).norm() > 0.005;
  if (turned + 0.02 * rate >= std::abs(turn_rad_) - params_.turn_tolerance_deg * kDeg || slid ||
      hand_turn >= std::abs(turn_rad_) + 20 * kDeg) {
    X_WH_hold_ = world.hand_pose(0);
    Enter(Stage::kGrip, t_s);
    return true;
  }
  const double signed_turn = turn_rad_ < 0 ? -hand_turn : hand_turn;
  commands.Command(
      0, {X_WH_hold_ * Pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond(Eigen::AngleAxisd(
                                                         signed_turn, Eigen::Vector3d::UnitZ()))),
          std::max(0.5, params_.turn_grip_fraction * world.gripper(0).max_force_n)});
  return true;
}

// One step of a slide: the target runs ahead at push speed; the pads slip while the support holds
// the object. Stops at the slide's length, at the support, when wedged, or turned.
bool SupportPush::SlideStep(const sim::WorldView& world, CommandSink& commands, double t_s) {
  const double in_stage = t_s - stage_start_s_;
  const Pose X_OH_now = world.object_pose().inverse() * world.hand_pose(0);
  const double slid = (X_OH_now.translation() - s_OH_start_).dot(slide_O_);
  const double travel = std::min(in_stage * params_.push_speed_m_s, slide_m_ + 0.01);
  const double hand_lead = world.hand_pose(0).translation().dot(push_W_) + hand_reach_m_;
  // Stop too when the object starts to turn in the loose grip rather than slide: gripped
  // again it stays in the hand, where pushing on would tip it out.
  const double turned = Eigen::AngleAxisd(R_OH_start_.inverse() * X_OH_now.rotation()).angle();
  const bool hand_at_support = !hand_passes_support_ && hand_lead > support_level_m_ - 0.002;
  const double width_m = world.finger_width_m(0);
  recent_widths_.emplace_back(t_s, width_m);
  std::erase_if(recent_widths_,
                [&](const auto& sample) { return sample.first < t_s - kWedgeWindow_s; });
  double narrowest_m = width_m;
  for (const auto& sample : recent_widths_) narrowest_m = std::min(narrowest_m, sample.second);
  const bool wedged = width_m - narrowest_m > kWedgeOpening_m;
  if (slid >= slide_m_ - params_.tolerance_m || hand_at_support || wedged ||
      in_stage * params_.push_speed_m_s > slide_m_ + 0.02 || turned > params_.max_turn_deg * kDeg) {
    X_WH_hold_ = world.hand_pose(0);
    Enter(Stage::kGrip, t_s);
    return true;
  }
  commands.Command(0, {Pose(X_WH_hold_.translation() + slide_W_ * travel, X_WH_hold_.rotation()),
                       loose_grip_n_});
  return true;
}

bool SupportPush::Act(const Observation& now, CommandSink& commands) {
  const sim::WorldView& world = now.world;
  const double t_s = now.t_s;
  const double grip = grip_force_n_;
  const double in_stage = t_s - stage_start_s_;
  CommandSupport(commands, in_stage);
  switch (stage_) {
    case Stage::kLift:
      commands.Command(0, {Between(X_WH_start_, X_WH_lifted_, in_stage / params_.move_s), grip});
      if (in_stage >= params_.move_s) {
        travel_leg_ = 0;
        Enter(AfterLift(), t_s);
      }
      return true;
    case Stage::kTravel: {
      // Along the planned waypoints, each leg at most 10 cm/s and 1 rad/s, at rest at each one.
      const Pose& from = travel_WH_[travel_leg_];
      const Pose& to = travel_WH_[travel_leg_ + 1];
      const double leg_s = std::max({0.3, (to.translation() - from.translation()).norm() / 0.1,
                                     from.rotation().angularDistance(to.rotation()) / 1.0});
      commands.Command(0, {Between(from, to, in_stage / leg_s), grip});
      if (in_stage >= leg_s) {
        if (++travel_leg_ + 1 < travel_WH_.size()) {
          Enter(Stage::kTravel, t_s);
        } else {
          Enter(Stage::kSettle, t_s);
        }
      }
      return true;
    }
    case Stage::kSettle:
      commands.Command(0, {X_WH_above_, grip});
      if (in_stage >= 0.2) Enter(Stage::kLower, t_s);
      return true;
    case Stage::kTurn:
      commands.Command(0, {Between(X_WH_lifted_, X_WH_turned_, in_stage / params_.move_s), grip});
      if (in_stage >= params_.move_s) Enter(Stage::kCarry, t_s);
      return true;
    case Stage::kCarry:
      commands.Command(0, {Between(X_WH_turned_, X_WH_above_, in_stage / params_.move_s), grip});
      if (in_stage >= params_.move_s + 0.2) Enter(Stage::kLower, t_s);
      return true;
    case Stage::kLower: {
      // Down until the support carries some of the object's weight, then stay where the hand is.
      const double depth = std::min(in_stage * params_.lower_speed_m_s, 3 * params_.clearance_m);
      commands.Command(
          0, {Pose(X_WH_above_.translation() + slide_W_ * depth, X_WH_above_.rotation()), grip});
      if (TouchesSupport(world) || depth >= 3 * params_.clearance_m) {
        X_WH_hold_ = world.hand_pose(0);
        const Pose X_OH = world.object_pose().inverse() * world.hand_pose(0);
        s_OH_start_ = X_OH.translation();
        R_OH_start_ = X_OH.rotation();
        Enter(Stage::kLoosen, t_s);
      }
      return true;
    }
    case Stage::kLoosen:
      commands.Command(0, {X_WH_hold_, loose_grip_n_});
      if (in_stage >= kSettle_s) {
        last_turned_rad_ = 0.0;
        last_t_s_ = t_s;
        recent_widths_.clear();
        Enter(Stage::kPush, t_s);
      }
      return true;
    case Stage::kPush:
      return turn_rad_ != 0.0 ? TurnStep(world, commands, t_s) : SlideStep(world, commands, t_s);
    case Stage::kGrip:
      commands.Command(0, {X_WH_hold_, grip});
      if (in_stage >= kSettle_s) {
        X_WH_above_ = Pose(X_WH_hold_.translation() - push_W_ * params_.lift_m,
                           X_WH_hold_.rotation());  // off the face
        Enter(Stage::kRaise, t_s);
      }
      return true;
    case Stage::kRaise:
      commands.Command(0, {Between(X_WH_hold_, X_WH_above_, in_stage / params_.move_s), grip});
      if (in_stage >= params_.move_s + 0.2) {
        // After a turn the object's weight may twist it in the pads through the final hold: where
        // its swing is clear of the fixtures, the hand turns about its grasp axis so that it hangs
        // below the axis, as pivot does.
        const Eigen::Vector3d com_H = world.hand_pose(0).inverse() * world.object_pose() * com_O_;
        const bool hang = turn_rad_ != 0.0 && std::hypot(com_H.x(), com_H.y()) > 1e-3 &&
                          !LoadCollides(X_WH_above_, swing_load_H_, FixtureBoxes(world.fixtures()),
                                        kSupportGap_m);
        if (!hang) {
          Enter(Stage::kDone, t_s);
          return true;
        }
        X_WH_hang_ = Pose(X_WH_above_.translation(), HorizontalAxisWithBelow(X_WH_above_, com_H));
        Enter(Stage::kHang, t_s);
      }
      return true;
    case Stage::kHang:
      commands.Command(0, {Pose(X_WH_above_.translation(),
                                X_WH_above_.rotation().slerp(Smooth(in_stage / params_.move_s),
                                                             X_WH_hang_.rotation())),
                           grip});
      if (in_stage >= params_.move_s + kSettle_s) Enter(Stage::kDone, t_s);
      return true;
    case Stage::kDone:
      return false;
  }
  return false;
}

}  // namespace ihm::strategies::internal
