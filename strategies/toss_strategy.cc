#include "strategies/toss_strategy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

#include "core/format.h"
#include "core/input_error.h"
#include "core/internal/json_node.h"
#include "core/log.h"
#include "core/mesh.h"
#include "strategies/internal/motion.h"
#include "strategies/internal/param_reader.h"
#include "strategies/internal/toss_geometry.h"
#include "strategies/motion_planner.h"
#include "strategies/pivot_strategy.h"

namespace ihm::strategies {
namespace {

constexpr double kOpenBudget_s = 0.08;   // planned for the pads to open before the hand backs off
constexpr double kCloseBudget_s = 0.06;  // planned for the pads to close at the new grasp
constexpr double kCatch_s = 0.05;        // the hand stays on the flight while the pads close
constexpr double kIdealFlight_s = 0.25;  // a spin's time in the air on an ideal arm
// With a real finger drive: a spin's pads open wider than the object by as much as they can open
// and close again in half the flight, from 1.5 to 4 mm a side (a potted meat can wobbling in its
// spin stalled on pads 1.5 mm off it); the hand stays on the flight this long after they have
// closed, and the object flies free for at least this long between.
constexpr double kMinSpinGap_m = 0.003, kMaxSpinGap_m = 0.008;
constexpr double kCatchMargin_s = 0.02;
constexpr double kMinFree_s = 0.05;
// The share of the arm's speed, acceleration and turn rate a toss plans with: the wrist's
// controller lags its target a little, and the catch must still match the flight.
constexpr double kArmShare = 0.9;
// Following the object's fall, the open hand needs g and this much more: the grasp point's pull
// round the spinning object's centre of mass, and the corrections to the flight seen once the
// pads are open. A YuMi's arm, 9.9 of its 11 m/s² planned with, lags a falling object by
// millimetres a tenth of a second (a gelatin box drifted 7 mm onto a pad, caught 8° short).
constexpr double kFollowMargin_m_s2 = 1.5;
// A regrasp in flight is for a change of at least this much: anything smaller, the throw is not
// worth.
constexpr double kMinRegraspTurn_deg = 20.0;
constexpr double kMinRegraspMove_m = 0.005;
// The most a spin's open hand turns in flight to catch the object hanging.
constexpr double kMaxHandTurn_rad = 60 * kDeg;
// A spin is observed this long after the release, once the pads are open, and the open hand's
// turn planned again from it by at most kMaxHandTurnChange_rad.
constexpr double kSpinSettle_s = 0.04;
constexpr double kMaxHandTurnChange_rad = 45 * kDeg;
// The most the spin axis may stray in a free flight (SpinAxisStray) before a turn is regrasped.
constexpr double kMaxSpinAxisStray_rad = 12 * kDeg;
// The pads close on the flying object with at most this force, and grip fully once the hand
// brakes. Driven harder across the open stroke, the pads strike the object and Bullet's contact
// throws it (its kinetic energy jumps by over 1 J in a step: a divergence): the Robotiq's 235 N
// on every tuna can and cracker box, the Franka's 70 N on a 0.6 kg mustard bottle.
constexpr double kCatchGrip_n = 40.0;
// Caught and braked, an object still pressing on a fixture with more than this (the force the
// rules count as a touch) is lifted off it by kClear_m along the contacts' normals, over
// kClear_s, before the final hold: a caught fork's tines come to rest on the table below.
constexpr double kTouch_n = 0.01;
constexpr double kClear_m = 0.01;
constexpr double kClear_s = 0.2;

// The unit direction that takes the object off what it presses on besides the hands (the sum of
// those contacts' normals, pointing into the object), or nothing when it touches only hands.
std::optional<Eigen::Vector3d> AwayFromFixtures(const sim::WorldView& world) {
  Eigen::Vector3d away = Eigen::Vector3d::Zero();
  for (const sim::ObjectTouch& touch : sim::ObjectTouches(world)) {
    if (touch.role != BodyRole::kHand && touch.normal_force_n > kTouch_n) away += touch.normal_W;
  }
  if (away.norm() < 1e-9) return std::nullopt;
  return away.normalized();
}

// The wrist's share of its force limit a planned hand motion may ask for.
constexpr double kWristShare = 0.9;

// The largest acceleration of the palm's centre, in the object frame O of a free-falling object
// that does not turn, as the hand goes smoothly from X_OH_a to X_OH_b in leg_s: the leg's own
// (second differences of the palm's path, 64 steps) plus the fall's g_O: what the wrist must give
// the palm, which feels no gravity (the arm carries its weight).
double PalmAccelerationOnLeg(const Pose& X_OH_a, const Pose& X_OH_b, double leg_s,
                             const fixtures::GripperModel& gripper, const Eigen::Vector3d& g_O) {
  constexpr int kSteps = 64;
  const Eigen::Vector3d palm_H = fixtures::X_HPalm(gripper).translation();
  const double h = leg_s / kSteps;
  const auto palm_O = [&](int i) {
    return internal::Between(X_OH_a, X_OH_b, static_cast<double>(i) / kSteps) * palm_H;
  };
  double largest = 0.0;
  for (int i = 1; i < kSteps; ++i) {
    const Eigen::Vector3d along_O = (palm_O(i + 1) - 2 * palm_O(i) + palm_O(i - 1)) / (h * h);
    largest = std::max(largest, (along_O + g_O).norm());
  }
  return largest;
}

// Why the grip cannot throw the object up at accel_m_s2, or nothing: the pads' friction,
// 2 μ F, must carry its weight and the throw's push, m (g + a), with a margin of 1.5 (a
// 0.67 kg hammer thrown at 12 m/s² in the YuMi's 20 N twisted out of the pads mid-throw).
std::optional<std::string> GripCannotThrow(const PlanContext& context, double accel_m_s2) {
  const double mu = std::max(context.task.object.friction, 0.05);
  const double friction_n = 2.0 * mu * context.grip_force_n;
  const double needed_n =
      context.task.object.mass_kg * (context.world.gravity_W().norm() + accel_m_s2);
  constexpr double kThrowSafety = 1.5;
  if (needed_n * kThrowSafety <= friction_n) return std::nullopt;
  return "the grip's friction (" + FormatNumber(friction_n) + " N) cannot throw the object (" +
         FormatNumber(needed_n) + " N for its weight and the throw's " + FormatNumber(accel_m_s2) +
         " m/s^2, with a margin of 1.5)";
}

}  // namespace

std::unique_ptr<TossStrategy> TossStrategy::FromParams(const nlohmann::ordered_json& params,
                                                       const std::string& where) {
  internal::ParamReader read(params, where);
  Params p;
  p.flight_s = read.OptionalPositive(
      "flight_s");  // null: the longest the arm throws (kIdealFlight_s on an ideal one)
  p.throw_s = read.Positive("throw_s", p.throw_s);
  p.lead_s = read.Positive("lead_s", p.lead_s);
  p.brake_s = read.Positive("brake_s", p.brake_s);
  p.regrasp = read.Bool("regrasp", p.regrasp);
  p.accel_m_s2 = read.Positive("accel_m_s2", p.accel_m_s2);
  p.throw_accel_m_s2 = read.Positive("throw_accel_m_s2", p.throw_accel_m_s2);
  p.angular_accel_rad_s2 = read.Positive("angular_accel_rad_s2", p.angular_accel_rad_s2);
  p.clearance_m = read.Positive("clearance_m", p.clearance_m);
  p.max_flight_s = read.Positive("max_flight_s", p.max_flight_s);
  p.hang_at_catch = read.Bool("hang_at_catch", p.hang_at_catch);
  p.hang_tolerance_deg = read.Positive("hang_tolerance_deg", p.hang_tolerance_deg);
  read.Finish();
  auto strategy = std::make_unique<TossStrategy>(p);
  strategy->parameters_ = read.values();
  return strategy;
}

std::optional<std::string> TossStrategy::Plan(const PlanContext& context) {
  const Task& task = context.task;
  gravity_W_ = context.world.gravity_W();
  grip_force_n_ = context.grip_force_n;
  mass_kg_ = task.object.mass_kg;
  constexpr double kLeastGravity_m_s2 =
      0.1;  // below it a throw would not come back in any flight worth planning
  if (gravity_W_.norm() < kLeastGravity_m_s2) {
    return "a toss needs gravity to bring the object back; the scene's is " +
           FormatNumber(gravity_W_.norm()) + " m/s^2";
  }
  const TriangleMesh mesh_O =
      Transformed(*internal::ObjectMesh_M(context), task.object.X_MO.inverse());
  com_O_ = VolumeCentroid(mesh_O);
  object_boxes_O_ = internal::ObjectBoxes(mesh_O, 8);
  obstacles_W_ = internal::ObstacleBoxes(context.world);
  X_WH_start_ = context.world.hand_pose(0);
  X_HO_throw_ = X_WH_start_.inverse() * context.world.object_pose();
  stage_ = Stage::kThrow;
  stage_start_s_ = 0.0;
  previous_t_s_ = -1.0;
  // Both forms open the pads at the release: a part of the object in a finger's way out would be
  // struck and kicked off its flight (a toy airplane's, into a wall beside it).
  const Pose X_OH_now = context.world.object_pose().inverse() * X_WH_start_;
  if (const std::optional<double> struck = internal::StruckByOpening(
          mesh_O, context.world.gripper(0), X_OH_now, context.world.finger_width_m(0))) {
    return "opening the hand at the release would strike the object " +
           FormatNumber(*struck * 1000) + " mm from the grasp axis, behind a finger";
  }
  std::string why;
  const std::optional<double> turn = internal::TurnAboutGraspAxis(task, &why);
  if (!turn && !params_.regrasp)
    return why + "; with regrasp off, a toss spins the object about the grasp axis and keeps them";
  if (!turn) return PlanRegrasp(context, mesh_O, why);
  regrasp_ = false;
  const double theta = *turn;
  if (std::abs(theta) < 10 * kDeg) return "a turn under 10 degrees is too small to toss";
  target_turn_rad_ = -theta;  // the hand turns by θ relative to the object: the object by −θ
  // The pads open a few millimetres where the finger drive takes its time (the full stroke
  // where it does not), and the flight is no longer than the arm can throw.
  const sim::WorldView& hardware = context.world;
  const fixtures::GripperModel& gripper = hardware.gripper(0);
  arm_limited_ = !hardware.arm(0).ideal();
  arm_turn_rate_rad_s_ = hardware.arm(0).limits.angular_speed_rad_s;
  flight_s_ = params_.flight_s.value_or(kIdealFlight_s);
  spin_open_width_m_.reset();
  open_s_ = close_s_ = 0.0;
  catch_s_ = kCatch_s;
  const fixtures::ArmModel& arm = hardware.arm(0);
  const double longest_flight_s =
      arm.ideal() ? flight_s_ : 2 * kArmShare * arm.limits.speed_m_s / gravity_W_.norm();
  double gap_m = 0.0;
  if (std::isfinite(gripper.finger_speed_m_s)) {
    gap_m = kMinSpinGap_m;
    while (gap_m + 0.0005 <= kMaxSpinGap_m &&
           fixtures::FingerTravelSeconds(gripper, gap_m + 0.0005) <= longest_flight_s / 4)
      gap_m += 0.0005;
    spin_open_width_m_ = std::min(gripper.max_width_m, hardware.finger_width_m(0) + gap_m);
    open_s_ = close_s_ = fixtures::FingerTravelSeconds(gripper, gap_m);
    catch_s_ = close_s_ + kCatchMargin_s;
  }
  if (!arm.ideal()) {
    // As long as the arm throws (the turn caught 5 % short in 0.25 s, 2.3 % in a Franka's 0.31),
    // or flight_s where given; at least as long as the pads need, no longer than the arm throws.
    const double speed_m_s = kArmShare * arm.limits.speed_m_s;
    flight_s_ = std::min(
        std::max(params_.flight_s.value_or(longest_flight_s), open_s_ + close_s_ + kMinFree_s),
        longest_flight_s);
    if (flight_s_ < open_s_ + close_s_ + kMinFree_s - 1e-9) {
      char text[300];
      std::snprintf(text, sizeof text,
                    "the pads need %.2f s to open %.0f mm and close again (the %s's %.0f mm/s), "
                    "and the object %.2f s in the "
                    "air between; the %s arm's %.2f m/s throw gives %.2f s of flight",
                    open_s_ + close_s_, gap_m * 1000, gripper.preset.c_str(),
                    gripper.finger_speed_m_s * 1000, kMinFree_s, arm.preset.c_str(), speed_m_s,
                    flight_s_);
      return std::string(text);
    }
  }
  // Up and back to the release height in flight_s_; spun so that it turns −θ relative to the
  // hand in that time, the open hand turning by hand_turn_in_flight_rad_ meanwhile.
  throw_s_ = params_.throw_s;
  throw_velocity_W_ = -gravity_W_ * flight_s_ / 2;
  if (auto cannot = FitThrowToTheArm(hardware, throw_velocity_W_.norm())) return *cannot;
  if (auto cannot = GripCannotThrow(context, throw_velocity_W_.norm() / throw_s_)) return *cannot;
  spin_axis_W_ = X_WH_start_.rotation() * Eigen::Vector3d::UnitZ();
  PlanSpin(context.world.object_pose());
  if (!arm.ideal()) {
    // The hand spins the object up with itself, then turns on in flight (a smoothstep, 1.5 times
    // its mean rate at the middle): both within the arm's turn rate.
    const double turn_rate_rad_s = kArmShare * arm.limits.angular_speed_rad_s;
    const double fastest_rad_s =
        std::max(std::abs(spin_rad_s_), 1.5 * std::abs(hand_turn_in_flight_rad_) / flight_s_);
    if (fastest_rad_s > turn_rate_rad_s) {
      char text[300];
      std::snprintf(text, sizeof text,
                    "the turn of %.0f degrees needs the hand to turn at %.2f rad/s in its %.2f s "
                    "flight (what the %s arm's "
                    "%.2f m/s throw gives); the arm turns it at most %.2f rad/s",
                    std::abs(theta) / kDeg, fastest_rad_s, flight_s_, arm.preset.c_str(),
                    kArmShare * arm.limits.speed_m_s, turn_rate_rad_s);
      return std::string(text);
    }
  }
  // Spun about an axis off its principal ones, a free object tumbles: the pads would close on it
  // tilted, or miss it. Such a turn is regrasped in flight instead, thrown without spin. (Not a
  // planar task's: the planar mode keeps the object in its plane, and it is not regrasped.)
  const Eigen::Vector3d spin_axis_O =
      context.world.object_pose().rotation().inverse() * spin_axis_W_;
  const double stray = internal::SpinAxisStray(VolumeInertia(mesh_O, task.object.mass_kg),
                                               spin_axis_O, spin_rad_s_, flight_s_);
  std::string why_not_spin;
  if (!task.planar && stray > kMaxSpinAxisStray_rad) {
    why_not_spin = "spun about the grasp axis the object would tumble " +
                   FormatNumber(stray / kDeg) + " degrees off it in flight (at most " +
                   FormatNumber(kMaxSpinAxisStray_rad / kDeg) + ")";
  } else if (const auto strikes = internal::SpinStrikesHand(mesh_O, context.world.gripper(0),
                                                            X_HO_throw_, target_turn_rad_)) {
    // Turned in the open hand, a large object swings into the palm (a sugar box's quarter turn).
    why_not_spin = "turned " + FormatNumber(std::abs(*strikes) / kDeg) +
                   " degrees in the open hand, the object would strike it";
  }
  if (!why_not_spin.empty()) {
    if (!params_.regrasp || task.planar) return why_not_spin;
    return PlanRegrasp(context, mesh_O, why_not_spin);
  }
  // Room for the flight: the open hand and the object at eight moments of the flight as planned
  // (released where the throw ends, up and turned by half its speed and spin times throw_s; the
  // object's centre of mass then flies off at the throw's speed plus the spin's pull round the
  // grasp axis; the hand on its grasp point), clear of whatever they were clear of before the
  // throw: a ledge over the hand, a wall the spinning object would drift or swing into.
  const sim::WorldView& world = context.world;
  const Pose X_WO = world.object_pose();
  const double open_m = world.gripper(0).max_width_m;
  if (!RunsInto(world, X_WH_start_, open_m, X_WO)) {
    const Eigen::Quaterniond turned_at_release(
        Eigen::AngleAxisd(spin_rad_s_ * throw_s_ / 2, spin_axis_W_));
    X_WH_release_ = Pose(X_WH_start_.translation() + throw_velocity_W_ * throw_s_ / 2,
                         turned_at_release * X_WH_start_.rotation());
    X_HO_release_ = X_WH_start_.inverse() * X_WO;
    X_WO_release_ = X_WH_release_ * X_HO_release_;
    omega_W_ = spin_axis_W_ * spin_rad_s_;
    v_com_W_ =
        throw_velocity_W_ + omega_W_.cross(X_WO_release_ * com_O_ - X_WH_release_.translation());
    if (ThrowRunsInto(world, X_HO_release_))
      return "no room to toss: the throw would carry the object or the hand into a fixture";
    for (int k = 1; k <= 8; ++k) {  // the flight
      const Pose X_WO_flying = PredictedObject(flight_s_ * k / 8);
      const Pose X_WH_following(X_WO_flying * X_HO_release_.inverse().translation(),
                                HandRotationInFlight(flight_s_ * k / 8));
      if (RunsInto(world, X_WH_following, open_m, X_WO_flying)) {
        return "no room to toss: " + std::to_string(k * 100 / 8) +
               " % into its flight the object or the open hand would meet a fixture";
      }
    }
  }
  return std::nullopt;
}

std::optional<std::string> TossStrategy::PlanRegrasp(const PlanContext& context,
                                                     const TriangleMesh& mesh_O,
                                                     const std::string& why_not_turn) {
  const Task& task = context.task;
  const sim::WorldView& world = context.world;
  // Box2D's pads hold the object by the planar friction limits, which a release and a catch at
  // another grasp do not carry over (a slide ended where it began, 2.2 cm off); both engines
  // refuse it, so that they agree on what a planar task's strategies can do (docs/planar.md).
  if (task.planar)
    return why_not_turn + "; a planar task is not regrasped in flight (its slides are pushed)";
  if (!task.desired.X_OH) return why_not_turn;  // a Level II task: no grasp to catch at
  const Pose X_OH_i = world.object_pose().inverse() * world.hand_pose(0);
  const Pose& X_OH_d = *task.desired.X_OH;
  const double turn_deg = X_OH_i.rotation().angularDistance(X_OH_d.rotation()) / kDeg;
  const double move_m = (X_OH_d.translation() - X_OH_i.translation()).norm();
  if (turn_deg < kMinRegraspTurn_deg && move_m < kMinRegraspMove_m) {
    return why_not_turn + ", and turns the grasp by " + FormatNumber(turn_deg) +
           " degrees and moves it by " + FormatNumber(move_m * 1000) +
           " mm; a toss regrasps turns of " + std::to_string(int(kMinRegraspTurn_deg)) +
           " degrees or moves of " + std::to_string(int(kMinRegraspMove_m * 1000)) + " mm or more";
  }
  const fixtures::GripperModel& gripper = world.gripper(0);
  open_width_m_ = gripper.max_width_m;
  const auto& contacts = task.desired.contacts_O;
  if (contacts.size() == 2 && (contacts[1] - contacts[0]).norm() > open_width_m_ - 0.004) {
    return "the desired grasp is " + FormatNumber((contacts[1] - contacts[0]).norm() * 1000) +
           " mm wide; the open hand, " + FormatNumber(open_width_m_ * 1000) +
           " mm, could not catch it";
  }

  // The way round, in the object frame: back off, go round (OMPL), come in.
  const std::vector<Box> object_O = internal::ObjectBoxes(mesh_O, 8);
  const std::vector<Box> hand_H = internal::HandBoxes(gripper, open_width_m_);
  const std::optional<Pose> off_i =
      internal::BackedOff(X_OH_i, hand_H, mesh_O, object_O, params_.clearance_m);
  const std::optional<Pose> off_d =
      internal::BackedOff(X_OH_d, hand_H, mesh_O, object_O, params_.clearance_m);
  if (!off_i || !off_d) return "the open hand cannot back off the object along its approach axis";
  MotionPlanOptions options;
  options.clearance_m = params_.clearance_m;
  options.margin_m = 0.15;
  options.seed = context.rng();
  // The straight turn from one backed-off pose to the other, backed off further where that
  // clears it (the object's boxes reach past its vertices); else OMPL's way between them.
  std::vector<Pose> way;
  for (double extra = 0.0; extra <= 0.08 && way.empty(); extra += 0.005) {
    const Pose a = *off_i * Pose::FromTranslation(Eigen::Vector3d(-extra, 0, 0));
    const Pose b = *off_d * Pose::FromTranslation(Eigen::Vector3d(-extra, 0, 0));
    if (MotionClear(a, b, hand_H, object_O, options)) way = {a, b};
  }
  if (way.empty()) {
    const MotionPlan plan = PlanHandMotion(*off_i, *off_d, hand_H, object_O, options);
    if (!plan.solved) return "no way round the object for the open hand: " + plan.why;
    way = plan.waypoints_WH;
  }
  regrasp_OH_ = {X_OH_i};
  for (const Pose& p : way) regrasp_OH_.push_back(p);
  regrasp_OH_.push_back(X_OH_d);

  // Each leg a smooth start-stop under the relative acceleration limits (a smoothstep over T
  // peaks at 6·d/T²), slowed where the wrist could not carry it: the palm falls with the object
  // and moves along the leg, and the wrist's force limit (and the arm's acceleration) caps the
  // sum of both accelerations.
  const fixtures::ArmModel& arm = world.arm(0);
  const double wrist_accel_m_s2 = std::min(kWristShare * gripper.wrist_max_force_n /
                                               (gripper.wrist_mass_kg + 2 * gripper.finger_mass_kg),
                                           kArmShare * arm.limits.accel_m_s2);
  if (wrist_accel_m_s2 <= gravity_W_.norm()) {
    return why_not_turn +
           "; a regrasp's open hand must follow the object's fall, but the wrist and the " +
           arm.preset + " arm carry it at " + FormatNumber(wrist_accel_m_s2) +
           " m/s^2 at most (the fall's " + FormatNumber(gravity_W_.norm()) + ")";
  }
  const Eigen::Vector3d g_O =
      world.object_pose().rotation().inverse() * gravity_W_;  // a regrasped object does not turn
  regrasp_leg_end_s_.clear();
  double t = 0.0;
  for (std::size_t k = 0; k + 1 < regrasp_OH_.size(); ++k) {
    const double d = (regrasp_OH_[k + 1].translation() - regrasp_OH_[k].translation()).norm();
    const double angle = regrasp_OH_[k].rotation().angularDistance(regrasp_OH_[k + 1].rotation());
    double leg_s = std::max({0.02, std::sqrt(6 * d / params_.accel_m_s2),
                             std::sqrt(6 * angle / params_.angular_accel_rad_s2)});
    while (PalmAccelerationOnLeg(regrasp_OH_[k], regrasp_OH_[k + 1], leg_s, gripper, g_O) >
           wrist_accel_m_s2)
      leg_s *= 1.1;
    t += leg_s;
    regrasp_leg_end_s_.push_back(t);
  }
  // The pads open to the full stroke and close on the new grasp: at the finger drive's speed
  // where it has one. The throw must give that much flight, within the arm's speed.
  const double desired_width_m =
      contacts.size() == 2 ? (contacts[1] - contacts[0]).norm() : world.finger_width_m(0);
  open_s_ = std::max(kOpenBudget_s, fixtures::FingerTravelSeconds(
                                        gripper, open_width_m_ - world.finger_width_m(0)));
  close_s_ = std::max(kCloseBudget_s,
                      fixtures::FingerTravelSeconds(gripper, open_width_m_ - desired_width_m));
  catch_s_ =
      std::max(kCatch_s, fixtures::FingerTravelSeconds(gripper, open_width_m_ - desired_width_m) +
                             kCatchMargin_s);
  const double flight_s = open_s_ + t + close_s_;
  if (!arm.ideal() && flight_s > 2 * kArmShare * arm.limits.speed_m_s / gravity_W_.norm()) {
    char why[400];
    std::snprintf(
        why, sizeof why,
        "%s; its regrasp in flight needs %.2f s in the air (the pads open in %.2f s and close in "
        "%.2f s at the %s's "
        "%.0f mm/s, the way round takes %.2f s), but the %s arm's %.2f m/s throw gives %.2f s",
        why_not_turn.c_str(), flight_s, open_s_, close_s_, gripper.preset.c_str(),
        gripper.finger_speed_m_s * 1000, t, arm.preset.c_str(), kArmShare * arm.limits.speed_m_s,
        2 * kArmShare * arm.limits.speed_m_s / gravity_W_.norm());
    return std::string(why);
  }
  if (flight_s > params_.max_flight_s) {
    return "the regrasp needs " + FormatNumber(flight_s) + " s in flight (max_flight_s " +
           FormatNumber(params_.max_flight_s) + ")";
  }
  regrasp_ = true;
  throw_velocity_W_ = -gravity_W_ * flight_s / 2;
  throw_s_ = std::max(params_.throw_s, throw_velocity_W_.norm() / params_.throw_accel_m_s2);
  if (auto why = FitThrowToTheArm(world, throw_velocity_W_.norm())) return *why;
  if (auto why = GripCannotThrow(context, throw_velocity_W_.norm() / throw_s_)) return *why;
  spin_axis_W_ = X_WH_start_.rotation() * Eigen::Vector3d::UnitZ();
  spin_rad_s_ = 0.0;
  hand_turn_in_flight_rad_ = 0.0;
  // Room for the throw and the flight: the hand gripping the object on its way up (8 moments),
  // then the object flying straight up and back without turning and the open hand on its way
  // round it (16 moments), clear of whatever they were clear of before the throw.
  const Pose X_WO = world.object_pose();
  if (!RunsInto(world, X_WH_start_, open_width_m_, X_WO)) {
    if (ThrowRunsInto(world, X_WH_start_.inverse() * X_WO)) {
      return "no room to toss: the throw would carry the object or the hand into a fixture";
    }
    const Pose X_WO_release = Pose::FromTranslation(throw_velocity_W_ * (throw_s_ / 2)) * X_WO;
    for (int k = 1; k <= 16; ++k) {
      const double in_flight_s = flight_s * k / 16;
      const Pose X_WO_flying = Pose::FromTranslation(throw_velocity_W_ * in_flight_s +
                                                     0.5 * gravity_W_ * in_flight_s * in_flight_s) *
                               X_WO_release;
      const Pose X_WH_round = X_WO_flying * RegraspAt(std::max(0.0, in_flight_s - open_s_));
      if (RunsInto(world, X_WH_round, open_width_m_, X_WO_flying)) {
        return "no room to toss: " + std::to_string(k * 100 / 16) +
               " % into its flight the object or the open hand would meet a fixture";
      }
    }
  }
  return std::nullopt;
}

std::optional<std::string> TossStrategy::FitThrowToTheArm(const sim::WorldView& world,
                                                          double throw_speed_m_s) {
  const fixtures::ArmModel& arm = world.arm(0);
  if (arm.ideal()) return std::nullopt;
  const double speed_m_s = kArmShare * arm.limits.speed_m_s,
               accel_m_s2 = kArmShare * arm.limits.accel_m_s2;
  if (accel_m_s2 < gravity_W_.norm() + kFollowMargin_m_s2) {
    char why[300];
    std::snprintf(why, sizeof why,
                  "the open hand must follow the object's fall at %.2f m/s^2 with %.1f to spare, "
                  "but the %s arm accelerates it at "
                  "%.2f m/s^2 (%.0f %% of its %.1f)",
                  gravity_W_.norm(), kFollowMargin_m_s2, arm.preset.c_str(), accel_m_s2,
                  kArmShare * 100, arm.limits.accel_m_s2);
    return std::string(why);
  }
  if (throw_speed_m_s > speed_m_s * (1 + 1e-9)) {  // the longest flight's own throw is within
    char why[200];
    std::snprintf(why, sizeof why,
                  "the toss needs a %.2f s flight, a throw at %.2f m/s; the %s arm throws at %.2f "
                  "m/s at most (%.2f s)",
                  2 * throw_speed_m_s / gravity_W_.norm(), throw_speed_m_s, arm.preset.c_str(),
                  speed_m_s, 2 * speed_m_s / gravity_W_.norm());
    return std::string(why);
  }
  throw_s_ = std::max(throw_s_, throw_speed_m_s / accel_m_s2);
  return std::nullopt;
}

sim::HandCommand TossStrategy::CommandFor(const Pose& X_WH, double grip_n) const {
  sim::HandCommand c{X_WH, grip_n, std::nullopt};
  if (grip_n <= 0.0 && !regrasp_) c.open_width_m = spin_open_width_m_;
  return c;
}

nlohmann::ordered_json TossStrategy::report() const {
  if (!regrasp_) {
    return {{"regrasp", false},
            {"flight_s", flight_s_},
            {"spin_deg_s", spin_rad_s_ / kDeg},
            {"hand_turn_in_flight_deg", hand_turn_in_flight_rad_ / kDeg}};
  }
  nlohmann::ordered_json way = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < regrasp_OH_.size(); ++k) {
    way.push_back({{"X_OH", ihm::internal::PoseToJson(regrasp_OH_[k])},
                   {"t_s", k == 0 ? 0.0 : regrasp_leg_end_s_[k - 1]}});
  }
  return {{"regrasp", true},
          {"flight_s", 2 * throw_velocity_W_.norm() / gravity_W_.norm()},
          {"throw_speed_m_s", throw_velocity_W_.norm()},
          {"throw_s", throw_s_},
          {"way_round", way}};
}

void TossStrategy::PlanSpin(const Pose& X_WO) {
  // The object turns in the world by ψ = spin · (throw_s/2 + flight_s) from now to the catch, the
  // hand by spin · throw_s/2 + hand_turn_in_flight; their difference is the turn −θ. Caught with
  // the hand still, ψ is fixed; turning the open hand frees ψ to end where the centre of mass
  // hangs (within hang_tolerance_deg), at the least turn of the hand.
  const double to_catch_s = throw_s_ / 2 + flight_s_;
  const double still_hand_psi = target_turn_rad_ * to_catch_s / flight_s_;
  double psi = still_hand_psi;
  const Eigen::Vector3d& axis = spin_axis_W_;
  const Eigen::Vector3d down_W =
      gravity_W_ - gravity_W_.dot(axis) * axis;  // gravity about the axis
  Eigen::Vector3d lever_W = X_WO * com_O_ - X_WH_start_.translation();
  lever_W -= lever_W.dot(axis) * axis;
  constexpr double kMinLever_m = 0.01;  // nearer the axis, the weight's torque on the pads is small
  if (params_.hang_at_catch && down_W.norm() > 0.3 * gravity_W_.norm() &&
      lever_W.norm() > kMinLever_m) {
    const double hanging = std::atan2(axis.dot(lever_W.cross(down_W)), lever_W.dot(down_W));
    // Of the spins that end within the tolerance of hanging, no faster than the still hand's and
    // the same way, the one that turns the open hand least, if by at most kMaxHandTurn_rad: a
    // faster spin is caught harder, and a hand swinging round faster than the object strikes it.
    const double tolerance = params_.hang_tolerance_deg * kDeg;
    const double hand_turn_per_psi = flight_s_ / to_catch_s;
    double best_hand_turn = kMaxHandTurn_rad;
    for (int k = -2; k <= 2; ++k) {
      const double centre = hanging + 2 * M_PI * k;
      const double candidate = std::abs(still_hand_psi - centre) <= tolerance ? still_hand_psi
                               : still_hand_psi > centre                      ? centre + tolerance
                                                                              : centre - tolerance;
      if (candidate * still_hand_psi < 0 || std::abs(candidate) > std::abs(still_hand_psi))
        continue;
      const double hand_turn = std::abs(candidate * hand_turn_per_psi - target_turn_rad_);
      if (hand_turn <= best_hand_turn) {
        best_hand_turn = hand_turn;
        psi = candidate;
      }
    }
  }
  spin_rad_s_ = psi / to_catch_s;
  hand_turn_in_flight_rad_ = spin_rad_s_ * flight_s_ - target_turn_rad_;
  planned_hand_turn_rad_ = hand_turn_in_flight_rad_;
  hand_turn_from_rad_ = 0.0;
  hand_turn_from_s_ = 0.0;
  // A real arm cannot stop the hand's turn at the release: it turns on from the throw's spin.
  hand_turn_from_rate_ = arm_limited_ ? spin_rad_s_ : 0.0;
  spin_observed_ = false;
}

double TossStrategy::HandTurnAt(double t) const {
  // A cubic from the turn and rate at hand_turn_from_s_ to hand_turn_in_flight_rad_ at rest at
  // flight_s_ (a smoothstep from rest).
  const double span_s = flight_s_ - hand_turn_from_s_;
  const double u = std::clamp((t - hand_turn_from_s_) / span_s, 0.0, 1.0);
  const double rise = u * u * (3 - 2 * u),
               from_rate = hand_turn_from_rate_ * span_s * (u * u * u - 2 * u * u + u);
  return hand_turn_from_rad_ + (hand_turn_in_flight_rad_ - hand_turn_from_rad_) * rise + from_rate;
}

Eigen::Quaterniond TossStrategy::HandRotationInFlight(double t) const {
  return (Eigen::Quaterniond(Eigen::AngleAxisd(HandTurnAt(t), spin_axis_W_)) *
          X_WH_release_.rotation())
      .normalized();
}

Pose TossStrategy::PredictedObject(double t_since_release) const {
  const double t = t_since_release - predicted_from_s_;
  const Eigen::Vector3d com_W = X_WO_release_ * com_O_ + v_com_W_ * t + 0.5 * gravity_W_ * t * t;
  const double angle = omega_W_.norm() * t;
  const Eigen::Quaterniond spin =
      angle > 1e-12 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega_W_.normalized()))
                    : Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond R_WO = (spin * X_WO_release_.rotation()).normalized();
  return Pose(com_W - R_WO * com_O_, R_WO);
}

Pose TossStrategy::RegraspAt(double t) const {
  double leg_start = 0.0;
  for (std::size_t k = 0; k < regrasp_leg_end_s_.size(); ++k) {
    if (t < regrasp_leg_end_s_[k]) {
      return internal::Between(regrasp_OH_[k], regrasp_OH_[k + 1],
                               (t - leg_start) / (regrasp_leg_end_s_[k] - leg_start));
    }
    leg_start = regrasp_leg_end_s_[k];
  }
  return regrasp_OH_.back();
}

bool TossStrategy::RunsInto(const sim::WorldView& world, const Pose& X_WH, double width_m,
                            const Pose& X_WO) const {
  return LoadCollides(X_WH, internal::HandBoxes(world.gripper(0), width_m), obstacles_W_, 0.0) ||
         LoadCollides(X_WO, object_boxes_O_, obstacles_W_, 0.0);
}

bool TossStrategy::ThrowRunsInto(const sim::WorldView& world, const Pose& X_HO) const {
  for (int k = 1; k <= 8; ++k) {  // the hand speeding up and turning as Act's throw does, gripped
    const double s = throw_s_ * k / 8, ramp = s * s / (2 * throw_s_);
    const Pose X_WH_throwing(
        X_WH_start_.translation() + throw_velocity_W_ * ramp,
        Eigen::Quaterniond(Eigen::AngleAxisd(spin_rad_s_ * ramp, spin_axis_W_)) *
            X_WH_start_.rotation());
    if (RunsInto(world, X_WH_throwing, world.finger_width_m(0), X_WH_throwing * X_HO)) return true;
  }
  return false;
}

double TossStrategy::BrakeDuration(const sim::WorldView& world, const Pose& X_WH_caught,
                                   const Pose& X_WO, double mass_kg) const {
  // Braking over brake_s the hand runs on by v·brake_s/2; where that would carry the object into
  // a fixture it was clear of at the catch, brake harder, as hard as the arm's force limit can
  // brake the hand and the object.
  double brake_s = params_.brake_s;
  const double width_m = world.finger_width_m(0);
  if (RunsInto(world, X_WH_caught, width_m, X_WO)) return brake_s;
  const Pose X_HO_caught = X_WH_caught.inverse() * X_WO;
  const auto runs_into_braking = [&](double duration_s) {  // anywhere along the way to rest
    for (int k = 1; k <= 8; ++k) {
      const double s = duration_s * k / 8;
      const Pose X_WH(catch_position_W_ + catch_velocity_W_ * (s - s * s / (2 * duration_s)),
                      catch_rotation_W_);
      if (RunsInto(world, X_WH, width_m, X_WH * X_HO_caught)) return true;
    }
    return false;
  };
  const fixtures::GripperModel& m = world.gripper(0);
  const double hardest_m_s2 =
      m.wrist_max_force_n / (m.wrist_mass_kg + 2 * m.finger_mass_kg + mass_kg);
  const double hardest_s = catch_velocity_W_.norm() / hardest_m_s2;
  while (brake_s > hardest_s && runs_into_braking(brake_s))
    brake_s = std::max(hardest_s, 0.8 * brake_s);
  return brake_s;
}

// The object's state this step, from its pose now and the last step's.
TossStrategy::Seen TossStrategy::See(const Observation& now) {
  Seen seen;
  seen.t_s = now.t_s;
  seen.in_stage = now.t_s - stage_start_s_;
  seen.X_WO = now.world.object_pose();
  seen.dt = previous_t_s_ >= 0 ? now.t_s - previous_t_s_ : 0.0;
  if (seen.dt > 0) {
    seen.v_com = (seen.X_WO * com_O_ - X_WO_previous_ * com_O_) / seen.dt;
    const Eigen::AngleAxisd d(seen.X_WO.rotation() * X_WO_previous_.rotation().inverse());
    seen.omega = d.axis() * d.angle() / seen.dt;
  }
  X_WO_previous_ = seen.X_WO;
  previous_t_s_ = now.t_s;
  return seen;
}

void TossStrategy::Command(CommandSink& commands, const Pose& X_WH, double grip_n) const {
  commands.Command(0, CommandFor(X_WH, grip_n));
}

Eigen::Vector3d TossStrategy::GraspPointAt(double t) const {
  return PredictedObject(t) * X_HO_release_.inverse().translation();
}

void TossStrategy::Enter(Stage stage, double t_s) {
  stage_ = stage;
  stage_start_s_ = t_s;
}

bool TossStrategy::Act(const Observation& now, CommandSink& commands) {
  const Seen seen = See(now);
  switch (stage_) {
    case Stage::kThrow:
      return ThrowStep(now.world, commands, seen);
    case Stage::kFlight:
      return regrasp_ ? RegraspFlightStep(now.world, commands, seen)
                      : SpinFlightStep(now.world, commands, seen);
    case Stage::kCatch:
      return CatchStep(now.world, commands, seen);
    case Stage::kBrake:
      return BrakeStep(now.world, commands, seen);
    case Stage::kClear:
      return ClearStep(commands, seen);
    case Stage::kDone:
      return false;
  }
  return false;
}

// Speed and spin ramp up together; the object turns with the hand about the grasp axis. At the
// end, release: open, and keep the state the flight is predicted from.
bool TossStrategy::ThrowStep(const sim::WorldView& world, CommandSink& commands, const Seen& seen) {
  const double grip = grip_force_n_;
  const double s = std::min(seen.in_stage, throw_s_);
  const Eigen::Vector3d p = X_WH_start_.translation() + throw_velocity_W_ * s * s / (2 * throw_s_);
  const double angle = spin_rad_s_ * s * s / (2 * throw_s_);
  const Eigen::Quaterniond R =
      Eigen::Quaterniond(Eigen::AngleAxisd(angle, spin_axis_W_)) * X_WH_start_.rotation();
  Command(commands, Pose(p, R.normalized()), grip);
  if (seen.in_stage >= throw_s_) {
    // Release: open, and keep the state the flight is predicted from.
    X_WO_release_ = seen.X_WO;
    X_WH_release_ = world.hand_pose(0);
    X_HO_release_ = X_WH_release_.inverse() * seen.X_WO;
    v_com_W_ = seen.v_com;
    omega_W_ = seen.omega;
    last_turn_rad_ = PivotStrategy::TurnAboutZ(X_HO_throw_, X_HO_release_);
    release_t_s_ = seen.t_s;
    release_width_m_ = world.finger_width_m(0);
    predicted_from_s_ = 0.0;
    regrasp_start_s_ = -1.0;
    if (regrasp_) regrasp_OH_.front() = X_HO_release_.inverse();
    clear_at_release_ =
        !RunsInto(world, X_WH_release_, world.gripper(0).max_width_m, X_WO_release_);
    Enter(Stage::kFlight, seen.t_s);
  }
  return true;
}

// On the object as it is seen (the hand follows its flight whatever it does), once the pads have
// opened, along the way round.
bool TossStrategy::RegraspFlightStep(const sim::WorldView& world, CommandSink& commands,
                                     const Seen& seen) {
  const double flight = seen.t_s - release_t_s_;
  if (regrasp_start_s_ < 0 &&
      (world.finger_width_m(0) > open_width_m_ - 0.002 || flight > 2 * open_s_)) {
    regrasp_start_s_ = seen.t_s;
  }
  const double along = regrasp_start_s_ < 0 ? 0.0 : seen.t_s - regrasp_start_s_;
  Command(commands, seen.X_WO * RegraspAt(along), 0.0);
  if (along >= regrasp_leg_end_s_.back()) {
    Enter(Stage::kCatch, seen.t_s);
  }
  return true;
}

// The open hand follows the predicted flight, turning; the pads close when the observed turn in
// the hand, led by their closing time, reaches θ (or the object is about to land, or a real arm
// can follow no longer).
bool TossStrategy::SpinFlightStep(const sim::WorldView& world, CommandSink& commands,
                                  const Seen& seen) {
  const double flight = seen.t_s - release_t_s_;
  // Close when the observed turn in the hand since the throw began (the object slips a little
  // in the spinning pads), led by the pads' closing time, reaches θ.
  const double turned =
      PivotStrategy::TurnAboutZ(X_HO_throw_, world.hand_pose(0).inverse() * seen.X_WO);
  const double open_m = spin_open_width_m_.value_or(world.gripper(0).max_width_m);
  if (!spin_observed_ && flight >= kSpinSettle_s &&
      (world.finger_width_m(0) > open_m - 0.002 || flight >= std::max(kOpenBudget_s, open_s_)) &&
      flight < flight_s_ - kSpinSettle_s) {
    ReplanHandTurn(seen, flight, turned);
  }
  Command(commands, Pose(GraspPointAt(flight), HandRotationInFlight(flight)), 0.0);
  const double rate = seen.dt > 0 ? (turned - last_turn_rad_) / seen.dt : 0.0;
  last_turn_rad_ = turned;
  // Led by the time the pads take to reach the object, the drive's where it has limits.
  const double lead_s =
      params_.lead_s +
      fixtures::FingerReachSeconds(world.gripper(0), world.finger_width_m(0) - release_width_m_);
  // The object spins on as it does, but the open hand's turn goes on as planned over the lead
  // (slowing to rest, or turning back), not at its rate now: the turn in the hand then.
  const double hand_rate_rad_s = (HandTurnAt(flight + 0.001) - HandTurnAt(flight - 0.001)) / 0.002;
  const double hand_turn_in_lead_rad = HandTurnAt(flight + lead_s) - HandTurnAt(flight);
  const double turned_at_catch =
      turned + rate * lead_s + (hand_rate_rad_s * lead_s - hand_turn_in_lead_rad);
  const bool reached =
      (turned_at_catch - target_turn_rad_) * (target_turn_rad_ < 0 ? -1.0 : 1.0) >= 0.0;
  // Fallen below the release and about to carry the object into a fixture: catch it now,
  // turned or not, rather than let it land.
  const bool landing =
      clear_at_release_ && flight > flight_s_ &&
      RunsInto(world,
               Pose(GraspPointAt(flight + catch_s_), HandRotationInFlight(flight + catch_s_)),
               world.gripper(0).max_width_m, PredictedObject(flight + catch_s_));
  // A real arm cannot follow the fall past the planned flight (the object then falls faster
  // than it throws): the pads close in time to hold it by then, turned or not.
  const bool last_chance = arm_limited_ && flight + lead_s >= flight_s_;
  if (reached || landing || last_chance || flight > 2 * flight_s_) {
    Enter(Stage::kCatch, seen.t_s);
  }
  return true;
}

// The pads are open: the hand's turn to flight_s is planned again from the spin now seen, so that
// the object is turned θ in it then (the throw's spin lags on a heavy box: a cracker box's 30°
// turn, spun at half the plan, fell 40 cm before it).
void TossStrategy::ReplanHandTurn(const Seen& seen, double flight, double turned) {
  spin_observed_ = true;
  const double observed_spin = seen.omega.dot(spin_axis_W_);
  if (arm_limited_)
    hand_turn_from_rate_ = (HandTurnAt(flight + 0.001) - HandTurnAt(flight - 0.001)) / 0.002;
  hand_turn_from_rad_ = HandTurnAt(flight);
  hand_turn_from_s_ = flight;
  // The flight is predicted from now on: the opening pads nudge it too. (The velocity over
  // the last step is the one half a step ago.)
  X_WO_release_ = seen.X_WO;
  v_com_W_ = seen.v_com + gravity_W_ * (seen.dt / 2);
  omega_W_ = seen.omega;
  predicted_from_s_ = flight;
  const double needed =
      turned + observed_spin * (flight_s_ - flight) + hand_turn_from_rad_ - target_turn_rad_;
  // By at most kMaxHandTurnChange_rad, and on a real arm at most what it turns in the time
  // left.
  const double change_rad =
      arm_limited_ ? std::min(kMaxHandTurnChange_rad,
                              kArmShare * arm_turn_rate_rad_s_ * (flight_s_ - flight) / 1.5)
                   : kMaxHandTurnChange_rad;
  hand_turn_in_flight_rad_ =
      std::clamp(needed, planned_hand_turn_rad_ - change_rad, planned_hand_turn_rad_ + change_rad);
}

// Still along the flight while the pads close, then brake from there.
bool TossStrategy::CatchStep(const sim::WorldView& world, CommandSink& commands, const Seen& seen) {
  const double grip = grip_force_n_;
  const double flight = seen.t_s - release_t_s_;
  const Pose X_WH = regrasp_ ? seen.X_WO * regrasp_OH_.back()
                             : Pose(GraspPointAt(flight), HandRotationInFlight(flight));
  Command(commands, X_WH, std::min(grip, kCatchGrip_n));
  if (seen.in_stage >= catch_s_) {
    catch_position_W_ = X_WH.translation();
    catch_rotation_W_ = X_WH.rotation();
    catch_velocity_W_ =
        regrasp_ ? Eigen::Vector3d(seen.v_com)
                 : Eigen::Vector3d((GraspPointAt(flight + 0.001) - X_WH.translation()) / 0.001);
    brake_actual_s_ = BrakeDuration(world, X_WH, seen.X_WO, mass_kg_);
    Enter(Stage::kBrake, seen.t_s);
  }
  return true;
}

// The velocity falls linearly to zero over the brake; then off any fixture the object presses on.
bool TossStrategy::BrakeStep(const sim::WorldView& world, CommandSink& commands, const Seen& seen) {
  const double grip = grip_force_n_;
  const double s = std::min(seen.in_stage, brake_actual_s_);
  const Eigen::Vector3d p =
      catch_position_W_ + catch_velocity_W_ * (s - s * s / (2 * brake_actual_s_));
  Command(commands, Pose(p, catch_rotation_W_), grip);
  if (seen.in_stage >= brake_actual_s_ + internal::kSettle_s) {
    const std::optional<Eigen::Vector3d> away = AwayFromFixtures(world);
    Enter(away ? Stage::kClear : Stage::kDone, seen.t_s);
    clear_from_W_ = p;
    clear_to_W_ = away ? Eigen::Vector3d(p + *away * kClear_m) : p;
  }
  return true;
}

// Smoothly off the fixture, then still for as long again.
bool TossStrategy::ClearStep(CommandSink& commands, const Seen& seen) {
  const double grip = grip_force_n_;
  const double u = std::min(seen.in_stage / kClear_s, 1.0);
  Command(commands,
          Pose(clear_from_W_ + (clear_to_W_ - clear_from_W_) * (u * u * (3 - 2 * u)),
               catch_rotation_W_),
          grip);
  if (seen.in_stage >= 2 * kClear_s) Enter(Stage::kDone, seen.t_s);
  return true;
}

}  // namespace ihm::strategies
