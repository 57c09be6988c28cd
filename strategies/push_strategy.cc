#include "strategies/push_strategy.h"

#include <algorithm>
#include <cmath>

#include "core/input_error.h"
#include "strategies/internal/motion.h"
#include "strategies/internal/param_reader.h"
#include "strategies/motion_planner.h"

namespace ihm::strategies {
namespace {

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
                                                       const std::string& where) {
  internal::ParamReader read(params, where);
  Params p;
  static_cast<internal::PushParams&>(p) = internal::ReadPushParams(read, where);
  p.fixture = read.OptionalString("fixture").value_or(p.fixture);
  if (p.fixture.empty() && params.is_object() && params.contains("fixture")) {
    throw InputError(where, "params.fixture", "must be a fixture's name, not \"\"");
  }
  read.Finish();
  auto strategy = std::make_unique<PushStrategy>(p);
  strategy->parameters_ = read.values();
  return strategy;
}

std::string PushStrategy::PlanSupport(const PlanContext& context, const Geometry& g) {
  const Task& task = context.task;
  const sim::WorldView& world = context.world;
  std::optional<SupportFace> face;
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
    if (!g.clears_support_plane && (f.wall || wide)) return g.hand_meets_support;
    push_W_ = -f.normal_W;
    const Eigen::Quaterniond R_WH_push =
        f.wall ? ClosingAxisUpWithSlideAlong(X_WH_start_, g.down_in_plane, push_W_)
               : internal::HorizontalAxisWithDown(X_WH_start_, g.down_in_plane);
    slide_W_ = R_WH_push * g.slide_in_plane;
    LiftAndTurn(R_WH_push);
    support_name_ = f.fixture->name;
    support_fixture_ = static_cast<int>(f.fixture - world.fixtures().data());
    if (const std::string why = TurnsInPads(task, g, f.fixture->friction); !why.empty())
      return why + " (" + support_name_ + ")";
    support_level_m_ = f.centre_W.dot(push_W_);
    if (!f.wall) {
      // High enough to carry the object over the top, its low end just above it.
      const double safe_z = f.centre_W.z() + params_.clearance_m + g.object_reach_m;
      if (X_WH_turned_.translation().z() < safe_z + 0.02) {
        X_WH_turned_ = Pose(Eigen::Vector3d(X_WH_lifted_.translation().x(),
                                            X_WH_lifted_.translation().y(), safe_z + 0.02),
                            R_WH_push);
        X_WH_lifted_ = Pose(X_WH_turned_.translation(), X_WH_start_.rotation());
      }
    }
    // The object's end a clearance off the face (its farthest point along the push), at the
    // nearest point inside the face's margins (on a face narrower than them, its centre).
    const Eigen::Vector3d low_from_centre = X_WH_turned_ * g.low_H - f.centre_W;
    const auto into_face = [&](const Eigen::Vector3d& axis, double half) {
      const double keep = half - std::min(params_.margin_m, half);
      const double along = low_from_centre.dot(axis);
      return (std::clamp(along, -keep, keep) - along) * axis;
    };
    const double off_face = f.centre_W.dot(f.normal_W) + params_.clearance_m + g.object_reach_m -
                            X_WH_turned_.translation().dot(f.normal_W);
    X_WH_above_ = Pose(X_WH_turned_.translation() + into_face(f.u_W, f.half_u_m) +
                           into_face(f.v_W, f.half_v_m) + off_face * f.normal_W,
                       R_WH_push);
    hand_passes_support_ = !g.clears_support_plane;
    if (hand_passes_support_ && !EndsClearOf(g, internal::FixtureBoxes({*f.fixture}))) {
      return g.hand_meets_support + " (" + support_name_ +
             "'s sides)";  // a narrow top the hand cannot pass
    }
    // From the lifted hand to in front of the face: a collision-free motion among the fixtures.
    return PlanTravel(world, g.mesh_H, g.down_in_plane, context.rng());
  };
  std::string why;
  const std::vector<SupportFace> faces = SupportCandidates(
      world.fixtures(), fixture_, X_WH_start_.translation(), params_.margin_m, &why);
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
  support_may_tip_ = face->wall || !face->Wide(params_.margin_m);
  return {};
}

bool PushStrategy::TouchesSupport(const sim::WorldView& world) const {
  double force = 0.0;
  for (const sim::ObjectTouch& touch : sim::ObjectTouches(world)) {
    if (touch.fixture == support_fixture_) force += touch.normal_force_n;
  }
  return force > 0.2;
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

}  // namespace ihm::strategies
