#include "strategies/push_strategy.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>

#include "core/input_error.h"
#include "core/mesh.h"
#include "strategies/internal/motion.h"
#include "strategies/internal/param_reader.h"
#include "strategies/motion_planner.h"
#include "strategies/pivot_strategy.h"

namespace ihm::strategies {
namespace {

constexpr double kSupportGap_m =
    0.003;  // left between the hand and the support when the push is done
constexpr double kPadHold_m =
    0.003;  // the loosened pads' share against a push beside the slide's line
// Loosened pads forced open by more than this within kWedgeWindow_s: the support wedges the
// object onto one pad (a curved banana), which it slips off a moment later; grip again now.
constexpr double kWedgeOpening_m = 0.001;
constexpr double kWedgeWindow_s = 0.1;

// A fixture face the object can be pushed against, in the world frame: its centre, its outward
// normal, two axes in it with the half sizes along them (a peg's top: the square in its disk).
struct SupportFace {
  const FixtureSpec* fixture = nullptr;
  Eigen::Vector3d centre_W, normal_W, u_W, v_W;
  double half_u_m = 0.0, half_v_m = 0.0;
  bool wall = false;  // a side, pushed sideways; otherwise a top, pushed down
  bool Wide(double margin_m) const { return half_u_m >= margin_m && half_v_m >= margin_m; }
};

// The top of a table, ledge, floor or peg standing upright.
std::optional<SupportFace> TopFace(const FixtureSpec& f) {
  if (f.type != "table" && f.type != "table_edge" && f.type != "ledge" && f.type != "floor" &&
      f.type != "peg") {
    return std::nullopt;
  }
  const Eigen::Matrix3d R_WF = f.X_WF.rotation().toRotationMatrix();
  if (R_WF.col(2).z() < 0.999) return std::nullopt;
  SupportFace face{&f,
                   f.X_WF * Eigen::Vector3d(0, 0, f.size_m.z() / 2),
                   R_WF.col(2),
                   R_WF.col(0),
                   R_WF.col(1),
                   f.size_m.x() / 2,
                   f.size_m.y() / 2};
  if (f.type == "peg")
    face.half_u_m = face.half_v_m = f.size_m.x() / 2 / std::sqrt(2.0);  // the square in its disk
  return face;
}

// Of a wall's upright sides, the one that faces p_W.
std::optional<SupportFace> WallFace(const FixtureSpec& f, const Eigen::Vector3d& p_W) {
  if (f.type != "wall") return std::nullopt;
  const Eigen::Matrix3d R_WF = f.X_WF.rotation().toRotationMatrix();
  std::optional<SupportFace> best;
  double best_ahead = 0.0;
  for (int axis = 0; axis < 2; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      const Eigen::Vector3d n = sign * R_WF.col(axis);
      if (std::abs(n.z()) > 0.01) continue;
      const Eigen::Vector3d centre = f.X_WF.translation() + n * f.size_m[axis] / 2;
      const double ahead = (p_W - centre).dot(n);
      if (ahead <= best_ahead) continue;
      const int other = 1 - axis;
      best = SupportFace{
          &f, centre, n, R_WF.col(2), R_WF.col(other), f.size_m.z() / 2, f.size_m[other] / 2, true};
      best_ahead = ahead;
    }
  }
  return best;
}

// The faces to push against, in the order to try them: the one named; else the wide tops below
// p_W, highest first, then the wall sides facing it, nearest first, then the narrow (peg) tops
// below it, highest first. None, with *why.
std::vector<SupportFace> SupportCandidates(const std::vector<FixtureSpec>& fixtures,
                                           const std::string& name, const Eigen::Vector3d& p_W,
                                           double margin_m, std::string* why) {
  const auto below = [&](const SupportFace& face) { return face.centre_W.z() <= p_W.z() - 0.02; };
  if (!name.empty()) {
    for (const FixtureSpec& f : fixtures) {
      if (f.name != name) continue;
      if (auto top = TopFace(f); top && below(*top)) return {*top};
      if (auto side = WallFace(f, p_W)) return {*side};
      *why = "fixture '" + name +
             "' has no face to push against: a table, ledge, floor or peg top below the object, or "
             "a wall's side facing it";
      return {};
    }
    *why = "the scene has no fixture named '" + name + "' (params.fixture)";
    return {};
  }
  std::vector<SupportFace> wide, walls, narrow;
  for (const FixtureSpec& f : fixtures) {
    if (auto top = TopFace(f); top && below(*top)) {
      (top->Wide(margin_m) ? wide : narrow).push_back(*top);
    } else if (auto side = WallFace(f, p_W)) {
      walls.push_back(*side);
    }
  }
  const auto higher = [](const SupportFace& a, const SupportFace& b) {
    return a.centre_W.z() > b.centre_W.z();
  };
  const auto nearer = [&](const SupportFace& a, const SupportFace& b) {
    return (p_W - a.centre_W).dot(a.normal_W) < (p_W - b.centre_W).dot(b.normal_W);
  };
  std::stable_sort(wide.begin(), wide.end(), higher);
  std::stable_sort(walls.begin(), walls.end(), nearer);
  std::stable_sort(narrow.begin(), narrow.end(), higher);
  std::vector<SupportFace> all = wide;
  all.insert(all.end(), walls.begin(), walls.end());
  all.insert(all.end(), narrow.begin(), narrow.end());
  if (all.empty())
    *why =
        "the scene has no table, ledge, floor or peg below the object, nor a wall, to push against";
  return all;
}

// A hand orientation for pushing sideways into a wall: the hand-frame direction `slide_H`
// (perpendicular to z) along `push_W` (horizontal), the closing axis vertical, so that the lower
// pad carries the object's weight while the loosened grip slides; z keeps the side `X_WH`'s z has.
Eigen::Quaterniond ClosingAxisUpWithSlideAlong(const Pose& X_WH, const Eigen::Vector3d& slide_H,
                                               const Eigen::Vector3d& push_W) {
  const Eigen::Vector3d up_W(0, 0,
                             (X_WH.rotation() * Eigen::Vector3d::UnitZ()).z() < 0 ? -1.0 : 1.0);
  Eigen::Matrix3d in_hand, in_world;
  in_hand << slide_H, Eigen::Vector3d::UnitZ(), slide_H.cross(Eigen::Vector3d::UnitZ());
  in_world << push_W, up_W, push_W.cross(up_W);
  return Eigen::Quaterniond(in_world * in_hand.transpose()).normalized();
}

}  // namespace

std::unique_ptr<PushStrategy> PushStrategy::FromParams(const nlohmann::ordered_json& params,
                                                       const std::string& where, Pusher pusher) {
  internal::ParamReader read(params, where);
  Params p;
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
  if (pusher == Pusher::kFixture) {
    p.fixture = read.OptionalString("fixture").value_or(p.fixture);
    if (p.fixture.empty() && params.is_object() && params.contains("fixture")) {
      throw InputError(where, "params.fixture", "must be a fixture's name, not \"\"");
    }
  } else if (params.is_object() && params.contains("fixture")) {
    throw InputError(where, "params.fixture",
                     "bimanual pushes against the second hand, not a fixture");
  }
  read.Finish();
  auto strategy = std::make_unique<PushStrategy>(p, pusher);
  strategy->parameters_ = read.values();
  return strategy;
}

Pose PushStrategy::SecondHandUnder(const sim::WorldView& world, const Eigen::Vector3d& p_W) const {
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

std::string PushStrategy::PlanTravel(const sim::WorldView& world, const TriangleMesh& mesh_H,
                                     const Eigen::Vector3d& down_H, std::uint64_t seed) {
  // The load: palm, fingers and the object's box, this one aligned with the slide so that it is
  // tight along it (the object's end must come within a centimetre of the support's top).
  std::vector<Box> load_H = internal::HandBoxes(world.gripper(0), world.finger_width_m(0));
  Eigen::Matrix3d R_HD;
  R_HD << down_H, Eigen::Vector3d::UnitZ().cross(down_H), Eigen::Vector3d::UnitZ();
  Eigen::AlignedBox3d box_D;
  for (const auto& v : mesh_H.vertices) box_D.extend(R_HD.transpose() * v);
  load_H.push_back({Pose(R_HD * box_D.center(), Eigen::Quaterniond(R_HD)), box_D.sizes()});
  const std::vector<Box> obstacles_W = internal::FixtureBoxes(world.fixtures());
  MotionPlanOptions options;
  options.clearance_m = params_.clearance_m / 2;
  options.seed = seed;
  const MotionPlan plan = PlanHandMotion(X_WH_lifted_, X_WH_above_, load_H, obstacles_W, options);
  if (!plan.solved) return "no way to the support: " + plan.why;
  travel_WH_ = plan.waypoints_WH;
  return {};
}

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

bool PushStrategy::TouchesSupport(const sim::WorldView& world) const {
  double force = 0.0;
  for (const sim::ObjectTouch& touch : sim::ObjectTouches(world)) {
    const bool support = pusher_ == Pusher::kFixture
                             ? touch.fixture == support_fixture_
                             : touch.role == BodyRole::kHand && touch.hand == 1;
    if (support) force += touch.normal_force_n;
  }
  return force > 0.2;
}

std::optional<std::string> PushStrategy::Plan(const PlanContext& context) {
  const Task& task = context.task;
  const sim::WorldView& world = context.world;
  std::string why_not;
  const std::optional<Eigen::Vector3d> slide_H = internal::SlideAlongPads(task, &why_not);
  turn_rad_ = 0.0;
  if (!slide_H) {
    // Against a table the support can hold the object while the hand turns about the grasp axis.
    std::string why_not_turn;
    const std::optional<double> turn = pusher_ == Pusher::kFixture
                                           ? internal::TurnAboutGraspAxis(task, &why_not_turn)
                                           : std::nullopt;
    if (!turn || std::abs(*turn) < 5 * kDeg) {
      return why_not + (pusher_ == Pusher::kFixture
                            ? "; pushing slides the grasp along the pads, or turns it 5 degrees or "
                              "more about the grasp axis"
                            : "; pushing slides the grasp along the pads");
    }
    turn_rad_ = *turn;
  }
  const Pose& X_OH_i = *task.initial.X_OH;
  const fixtures::GripperModel& gripper = world.gripper(0);
  const TriangleMesh mesh_H =
      Transformed(*internal::ObjectMesh_M(context), X_OH_i.inverse() * task.object.X_MO.inverse());
  const double width_m = world.finger_width_m(0);
  auto reach_along = [](const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& dir) {
    double reach = -std::numeric_limits<double>::infinity();
    for (const auto& p : points) reach = std::max(reach, p.dot(dir));
    return reach;
  };
  Eigen::Vector3d down_in_plane;   // in H, what points into the support's face
  Eigen::Vector3d slide_in_plane;  // in H, the way the hand moves in the push
  double object_reach = 0.0, hand_reach = 0.0;
  std::string hand_meets_support;
  if (turn_rad_ == 0.0) {
    slide_m_ = slide_H->norm();
    slide_O_ = X_OH_i.rotation() * *slide_H / slide_m_;
    slide_in_plane = Eigen::Vector3d(slide_H->x(), slide_H->y(), 0.0).normalized();
    const auto leaves_room = [&](const Eigen::Vector3d& dir) {
      return reach_along(mesh_H.vertices, dir) - fixtures::HandReachAlong(gripper, width_m, dir) -
                 kSupportGap_m >=
             slide_m_;
    };
    down_in_plane =
        RestingDirection(mesh_H, slide_in_plane, params_.max_tilt_deg * kDeg, leaves_room);
    // The fingers must stay short of the object's far end along the slide, by more than the slide.
    object_reach = reach_along(mesh_H.vertices, down_in_plane);
    hand_reach = fixtures::HandReachAlong(gripper, width_m, down_in_plane);
    reachable_slide_m_ = object_reach - hand_reach - kSupportGap_m;
    const double short_of_end_m =
        object_reach - hand_reach;  // < 0: the hand reaches past the object's end
    hand_meets_support = (short_of_end_m >= 0.0
                              ? "the hand reaches within " + std::to_string(short_of_end_m * 1000) +
                                    " mm of the object's end along the slide"
                              : "the hand reaches " + std::to_string(-short_of_end_m * 1000) +
                                    " mm past the object's end along the slide") +
                         "; sliding " + std::to_string(slide_m_ * 1000) +
                         " mm would put it on the support";
  } else {
    // The object's end that stands on the support while the hand turns by θ about z: in the hand
    // frame the down direction turns by −θ, and the hand must stay above the support throughout.
    // The loosened pads cannot keep the object from toppling, so it must stand: its centre of
    // mass over the footprint (its points within 1 mm of the support) in the pad plane. Of 72
    // directions in that plane whose turn keeps the hand 5 mm above, the steadiest.
    slide_m_ = 0.0;
    const Eigen::Vector3d com_H = VolumeCentroid(mesh_H);
    com_O_ = X_OH_i * com_H;
    swing_load_H_ = internal::HandBoxes(gripper, width_m);
    swing_load_H_.push_back(internal::SwingBox(mesh_H));
    double best = -std::numeric_limits<double>::infinity(), best_steady = best;
    for (int k = 0; k < 72; ++k) {
      const double a = 2 * M_PI * k / 72;
      const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0.0),
          across(-std::sin(a), std::cos(a), 0.0);
      const double reach = reach_along(mesh_H.vertices, dir);
      double hand = -std::numeric_limits<double>::infinity();
      for (int j = 0; j <= 12; ++j) {
        hand = std::max(
            hand, fixtures::HandReachAlong(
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
    hand_meets_support = "turning by " + std::to_string(turn_rad_ / kDeg) +
                         " degrees on a support, the hand would come within " +
                         std::to_string(best * 1000) + " mm of it";
  }
  // A table's top or a wall is as wide as the object's end: the hand must stay short of it. A
  // peg's top and the second hand's fingertips are narrower, and the hand may pass beside them
  // (checked below).
  const bool clears_support_plane = slide_m_ <= reachable_slide_m_;
  X_WH_start_ = world.hand_pose(0);
  hand_reach_m_ = hand_reach;
  // The object's low end once turned, in H: of the points within 3 mm of its far end towards the
  // support, the one nearest the slide's line through the pads, so that the support's push passes
  // through the grasp and does not turn the object in the loosened grip.
  Eigen::Vector3d low_H = mesh_H.vertices.front();
  double low_off_axis = std::numeric_limits<double>::infinity();
  for (const auto& v : mesh_H.vertices) {
    if (v.dot(down_in_plane) < object_reach - 0.003) continue;
    const double off_axis = (v - v.dot(slide_in_plane) * slide_in_plane).norm();
    if (off_axis < low_off_axis) {
      low_off_axis = off_axis;
      low_H = v;
    }
  }
  // Up, then turned so the slide points into the support's face: down, or into a wall.
  const auto lift_and_turn = [&](const Eigen::Quaterniond& R_WH_push) {
    X_WH_lifted_ = Pose(X_WH_start_.translation() + Eigen::Vector3d(0, 0, params_.lift_m),
                        X_WH_start_.rotation());
    X_WH_turned_ = Pose(X_WH_lifted_.translation(), R_WH_push);
  };
  // Whether hand 0, lowered onto the support and pushed on by the slide, clears the support's
  // boxes: past a narrow support's top, it passes beside it.
  const auto ends_clear_of = [&](const std::vector<Box>& support_W) {
    const Pose X_WH_end(X_WH_above_.translation() + slide_W_ * (params_.clearance_m + slide_m_),
                        X_WH_above_.rotation());
    return !LoadCollides(X_WH_end, internal::HandBoxes(gripper, width_m), support_W, kSupportGap_m);
  };
  hand_passes_support_ = false;
  std::optional<SupportFace> face;
  // Pushed beside the slide's line, the object turns in the loosened pads unless the support's
  // friction holds its end, over the end's distance from the grasp at the end of the slide (the
  // pads hold little more: kPadHold_m). The banana's tip is 47–53 mm beside the line; a box's end
  // that settles flat on the support has the line through it.
  const double off_line_m =
      turn_rad_ == 0.0 ? FootprintOffLine(mesh_H, down_in_plane, slide_in_plane) : 0.0;
  const auto turns_in_pads = [&](double support_friction) -> std::string {
    if (!params_.check_support_line || turn_rad_ != 0.0) return {};
    const double held_m =
        task.object.friction * support_friction * std::max(0.0, object_reach - slide_m_) +
        kPadHold_m;
    if (off_line_m <= held_m) return {};
    return "the support would push the object's end " + std::to_string(off_line_m * 1000) +
           " mm beside the slide's line through the pads, where its friction holds " +
           std::to_string(held_m * 1000) +
           " mm at the end of the slide: the object would turn in the loosened pads, not slide";
  };

  if (pusher_ == Pusher::kSecondHand) {
    // The support is hand 1's fingertips, raised under the object's low end where it is.
    if (world.hand_count() < 2)
      return "bimanual pushing needs a second hand in the scene (scenes/two_hands.json)";
    push_W_ = -Eigen::Vector3d::UnitZ();
    const Eigen::Quaterniond R_WH_push =
        internal::HorizontalAxisWithDown(X_WH_start_, down_in_plane);
    slide_W_ = R_WH_push * slide_in_plane;
    lift_and_turn(R_WH_push);
    X_WH_above_ = X_WH_turned_;
    const Eigen::Vector3d low_W = X_WH_turned_ * low_H;
    const double support_top_z = low_W.z() - params_.clearance_m;
    support_level_m_ = -support_top_z;
    X_WH1_start_ = world.hand_pose(1);
    X_WH1_support_ = SecondHandUnder(world, Eigen::Vector3d(low_W.x(), low_W.y(), support_top_z));
    X_WH1_below_ =
        Pose(X_WH1_support_.translation() - Eigen::Vector3d(0, 0, 0.06), X_WH1_support_.rotation());
    support_name_ = "hand1";
    if (const std::string why = turns_in_pads(world.gripper(1).pad_friction); !why.empty())
      return why;
    // Its way there, while hand 0 lifts and turns: clear of the fixtures and of hand 0 with the
    // object where they will be when it arrives (OMPL where the straight way is not). Where they
    // start and pass is not checked: the goal lies under the turned object, where the unturned
    // one may have been.
    std::vector<Box> obstacles_W = internal::FixtureBoxes(world.fixtures());
    std::vector<Box> load0_H = internal::HandBoxes(gripper, width_m);
    Eigen::AlignedBox3d object_H;
    for (const auto& v : mesh_H.vertices) object_H.extend(v);
    load0_H.push_back({Pose::FromTranslation(object_H.center()), object_H.sizes()});
    for (const Box& b : load0_H) obstacles_W.push_back({X_WH_turned_ * b.X_FB, b.size_m});
    MotionPlanOptions options;
    options.clearance_m = params_.clearance_m / 2;
    options.seed = context.rng();
    const MotionPlan way1 =
        PlanHandMotion(X_WH1_start_, X_WH1_below_, internal::HandBoxes(world.gripper(1), 0.0),
                       obstacles_W, options);
    if (!way1.solved) return "no way for the second hand to below the object: " + way1.why;
    approach1_WH_ = way1.waypoints_WH;
    if (!clears_support_plane) {
      std::vector<Box> hand1_W;
      for (const Box& b : internal::HandBoxes(world.gripper(1), 0.0))
        hand1_W.push_back({X_WH1_support_ * b.X_FB, b.size_m});
      if (!ends_clear_of(hand1_W)) return hand_meets_support + " (hand 1's fingers)";
      reachable_slide_m_ = slide_m_;
    }
    hand_passes_support_ = !clears_support_plane;
  } else {
    // Each candidate face in turn, until one can carry the push and has a way there; else the
    // first one's reason.
    const auto plan_on = [&](const SupportFace& f) -> std::string {
      const bool wide = f.Wide(params_.margin_m);
      if (turn_rad_ != 0.0 && (f.wall || !wide)) {
        return "turning the grasp on a support needs a wide top to stand the object on; fixture '" +
               f.fixture->name + "' is a " + (f.wall ? "wall" : "narrow top");
      }
      if (f.wall && task.planar) {
        return "pushing against wall '" + f.fixture->name +
               "' turns the closing axis vertical, out of a planar task's plane";
      }
      if (!clears_support_plane && (f.wall || wide)) return hand_meets_support;
      push_W_ = -f.normal_W;
      const Eigen::Quaterniond R_WH_push =
          f.wall ? ClosingAxisUpWithSlideAlong(X_WH_start_, down_in_plane, push_W_)
                 : internal::HorizontalAxisWithDown(X_WH_start_, down_in_plane);
      slide_W_ = R_WH_push * slide_in_plane;
      lift_and_turn(R_WH_push);
      support_name_ = f.fixture->name;
      support_fixture_ = static_cast<int>(f.fixture - world.fixtures().data());
      if (const std::string why = turns_in_pads(f.fixture->friction); !why.empty())
        return why + " (" + support_name_ + ")";
      support_level_m_ = f.centre_W.dot(push_W_);
      if (!f.wall) {
        // High enough to carry the object over the top, its low end just above it.
        const double safe_z = f.centre_W.z() + params_.clearance_m + object_reach;
        if (X_WH_turned_.translation().z() < safe_z + 0.02) {
          X_WH_turned_ = Pose(Eigen::Vector3d(X_WH_lifted_.translation().x(),
                                              X_WH_lifted_.translation().y(), safe_z + 0.02),
                              R_WH_push);
          X_WH_lifted_ = Pose(X_WH_turned_.translation(), X_WH_start_.rotation());
        }
      }
      // The object's end a clearance off the face (its farthest point along the push), at the
      // nearest point inside the face's margins (on a face narrower than them, its centre).
      const Eigen::Vector3d low_from_centre = X_WH_turned_ * low_H - f.centre_W;
      const auto into_face = [&](const Eigen::Vector3d& axis, double half) {
        const double keep = half - std::min(params_.margin_m, half);
        const double along = low_from_centre.dot(axis);
        return (std::clamp(along, -keep, keep) - along) * axis;
      };
      const double off_face = f.centre_W.dot(f.normal_W) + params_.clearance_m + object_reach -
                              X_WH_turned_.translation().dot(f.normal_W);
      X_WH_above_ = Pose(X_WH_turned_.translation() + into_face(f.u_W, f.half_u_m) +
                             into_face(f.v_W, f.half_v_m) + off_face * f.normal_W,
                         R_WH_push);
      hand_passes_support_ = !clears_support_plane;
      if (hand_passes_support_ && !ends_clear_of(internal::FixtureBoxes({*f.fixture}))) {
        return hand_meets_support + " (" + support_name_ +
               "'s sides)";  // a narrow top the hand cannot pass
      }
      // From the lifted hand to in front of the face: a collision-free motion among the fixtures.
      return PlanTravel(world, mesh_H, down_in_plane, context.rng());
    };
    std::string why;
    const std::vector<SupportFace> faces = SupportCandidates(
        world.fixtures(), params_.fixture, X_WH_start_.translation(), params_.margin_m, &why);
    if (faces.empty()) return why;
    std::string first_why;
    for (const SupportFace& f : faces) {
      const std::string cannot = plan_on(f);
      if (cannot.empty()) {
        face = f;
        break;
      }
      if (first_why.empty()) first_why = cannot;
    }
    if (!face) return first_why;
    if (hand_passes_support_) reachable_slide_m_ = slide_m_;
  }

  const double weight_n = task.object.mass_kg * world.gravity_W().norm();
  grip_force_n_ = context.grip_force_n;
  const bool may_tip = face && (face->wall || !face->Wide(params_.margin_m));
  loose_grip_n_ = std::max(
      {2.0, (may_tip ? params_.tip_loose_fraction : params_.loose_fraction) * context.grip_force_n,
       0.5 * weight_n});
  Enter(Stage::kLift, 0.0);
  return std::nullopt;
}

bool PushStrategy::Act(const Observation& now, CommandSink& commands) {
  const sim::WorldView& world = now.world;
  const double t_s = now.t_s;
  const double grip = grip_force_n_;
  const double in_stage = t_s - stage_start_s_;
  // The second hand: under the object while hand 0 lifts and turns it, up to it while hand 0
  // waits, still while it pushes, and down and away once hand 0 grips again.
  if (pusher_ == Pusher::kSecondHand) {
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
  switch (stage_) {
    case Stage::kLift:
      commands.Command(
          0, {internal::Between(X_WH_start_, X_WH_lifted_, in_stage / params_.move_s), grip});
      if (in_stage >= params_.move_s) {
        travel_leg_ = 0;
        Enter(pusher_ == Pusher::kFixture ? Stage::kTravel : Stage::kTurn, t_s);
      }
      return true;
    case Stage::kTravel: {
      // Along the planned waypoints, each leg at most 10 cm/s and 1 rad/s, at rest at each one.
      const Pose& from = travel_WH_[travel_leg_];
      const Pose& to = travel_WH_[travel_leg_ + 1];
      const double leg_s = std::max({0.3, (to.translation() - from.translation()).norm() / 0.1,
                                     from.rotation().angularDistance(to.rotation()) / 1.0});
      commands.Command(0, {internal::Between(from, to, in_stage / leg_s), grip});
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
      commands.Command(
          0, {internal::Between(X_WH_lifted_, X_WH_turned_, in_stage / params_.move_s), grip});
      if (in_stage >= params_.move_s) Enter(Stage::kCarry, t_s);
      return true;
    case Stage::kCarry:
      commands.Command(
          0, {internal::Between(X_WH_turned_, X_WH_above_, in_stage / params_.move_s), grip});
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
      if (in_stage >= internal::kSettle_s) {
        last_turned_rad_ = 0.0;
        last_t_s_ = t_s;
        recent_widths_.clear();
        Enter(Stage::kPush, t_s);
      }
      return true;
    case Stage::kPush: {
      const Pose X_OH_now = world.object_pose().inverse() * world.hand_pose(0);
      if (turn_rad_ != 0.0) {
        // The hand turns about its grasp axis at turn speed; the pads slip about the object,
        // which the support's friction holds. Stop when it has turned θ in the hand (led by 20 ms
        // of its rate), or slid 5 mm, or the hand has turned 20° past θ.
        const double hand_turn =
            std::min(in_stage * params_.turn_speed_deg_s * kDeg, std::abs(turn_rad_) + 20 * kDeg);
        const Pose X_HO_start = Pose(s_OH_start_, R_OH_start_).inverse();
        const double turned = -PivotStrategy::TurnAboutZ(X_HO_start, X_OH_now.inverse()) *
                              (turn_rad_ < 0 ? -1.0 : 1.0);
        const double rate = t_s > last_t_s_ ? (turned - last_turned_rad_) / (t_s - last_t_s_) : 0.0;
        last_turned_rad_ = turned;
        last_t_s_ = t_s;
        const bool slid = (X_OH_now.translation() - s_OH_start_).norm() > 0.005;
        if (turned + 0.02 * rate >= std::abs(turn_rad_) - params_.turn_tolerance_deg * kDeg ||
            slid || hand_turn >= std::abs(turn_rad_) + 20 * kDeg) {
          X_WH_hold_ = world.hand_pose(0);
          Enter(Stage::kGrip, t_s);
          return true;
        }
        const double signed_turn = turn_rad_ < 0 ? -hand_turn : hand_turn;
        commands.Command(
            0, {X_WH_hold_ *
                    Pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond(Eigen::AngleAxisd(
                                                      signed_turn, Eigen::Vector3d::UnitZ()))),
                std::max(0.5, params_.turn_grip_fraction * world.gripper(0).max_force_n)});
        return true;
      }
      // The target runs ahead at push speed; the pads slip while the support holds the object.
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
          in_stage * params_.push_speed_m_s > slide_m_ + 0.02 ||
          turned > params_.max_turn_deg * kDeg) {
        X_WH_hold_ = world.hand_pose(0);
        Enter(Stage::kGrip, t_s);
        return true;
      }
      commands.Command(0,
                       {Pose(X_WH_hold_.translation() + slide_W_ * travel, X_WH_hold_.rotation()),
                        loose_grip_n_});
      return true;
    }
    case Stage::kGrip:
      commands.Command(0, {X_WH_hold_, grip});
      if (in_stage >= internal::kSettle_s) {
        X_WH_above_ = Pose(X_WH_hold_.translation() - push_W_ * params_.lift_m,
                           X_WH_hold_.rotation());  // off the face
        Enter(Stage::kRaise, t_s);
      }
      return true;
    case Stage::kRaise:
      commands.Command(
          0, {internal::Between(X_WH_hold_, X_WH_above_, in_stage / params_.move_s), grip});
      if (in_stage >= params_.move_s + 0.2) {
        // After a turn the object's weight may twist it in the pads through the final hold: where
        // its swing is clear of the fixtures, the hand turns about its grasp axis so that it hangs
        // below the axis, as pivot does.
        const Eigen::Vector3d com_H = world.hand_pose(0).inverse() * world.object_pose() * com_O_;
        const bool hang = turn_rad_ != 0.0 && std::hypot(com_H.x(), com_H.y()) > 1e-3 &&
                          !LoadCollides(X_WH_above_, swing_load_H_,
                                        internal::FixtureBoxes(world.fixtures()), kSupportGap_m);
        if (!hang) {
          Enter(Stage::kDone, t_s);
          return true;
        }
        X_WH_hang_ =
            Pose(X_WH_above_.translation(), internal::HorizontalAxisWithBelow(X_WH_above_, com_H));
        Enter(Stage::kHang, t_s);
      }
      return true;
    case Stage::kHang:
      commands.Command(
          0, {Pose(X_WH_above_.translation(),
                   X_WH_above_.rotation().slerp(internal::Smooth(in_stage / params_.move_s),
                                                X_WH_hang_.rotation())),
              grip});
      if (in_stage >= params_.move_s + internal::kSettle_s) Enter(Stage::kDone, t_s);
      return true;
    case Stage::kDone:
      return false;
  }
  return false;
}

}  // namespace ihm::strategies
