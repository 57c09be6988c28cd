#include "strategies/toss_strategy.h"

#include <algorithm>
#include <cmath>

#include "core/input_error.h"
#include "core/mesh.h"
#include "core/mesh_io.h"
#include "strategies/internal/motion.h"
#include "strategies/pivot_strategy.h"

namespace ihm::strategies {
namespace {

constexpr double kDeg = M_PI / 180.0;
const Eigen::Vector3d kGravity_W(0, 0, -9.81);

}  // namespace

std::unique_ptr<TossStrategy> TossStrategy::FromParams(const nlohmann::ordered_json& params, const std::string& where) {
  if (!params.is_null() && !params.is_object()) throw InputError(where, "params", "must be a JSON object");
  Params p;
  p.flight_s = internal::PositiveParam(params, "flight_s", p.flight_s, where);
  p.throw_s = internal::PositiveParam(params, "throw_s", p.throw_s, where);
  p.lead_s = internal::PositiveParam(params, "lead_s", p.lead_s, where);
  p.brake_s = internal::PositiveParam(params, "brake_s", p.brake_s, where);
  return std::make_unique<TossStrategy>(p);
}

std::optional<std::string> TossStrategy::Plan(const TrialContext& context) {
  const Task& task = *context.task;
  std::string why;
  const std::optional<double> turn = internal::TurnAboutGraspAxis(task, &why);
  if (!turn) return why + "; a toss spins the object about the grasp axis and keeps them";
  const double theta = *turn;
  if (std::abs(theta) < 10 * kDeg) return "a turn under 10 degrees is too small to toss";
  target_turn_rad_ = -theta;  // the hand turns by θ relative to the object: the object by −θ
  com_O_ = VolumeCentroid(Transformed(LoadMesh(task.mesh_path()), task.object.X_MO.inverse()));
  // Up and back to the release height in flight_s; spun so that it turns −θ relative to the
  // hand (which stops turning at the release) in that time.
  X_WH_start_ = context.world->hand_pose(0);
  throw_velocity_W_ = -kGravity_W * params_.flight_s / 2;
  spin_axis_W_ = X_WH_start_.rotation() * Eigen::Vector3d::UnitZ();
  spin_rad_s_ = target_turn_rad_ / params_.flight_s;
  stage_ = Stage::kThrow;
  stage_start_s_ = 0.0;
  previous_t_s_ = -1.0;
  return std::nullopt;
}

Pose TossStrategy::PredictedObject(double t) const {
  const Eigen::Vector3d com_W = X_WO_release_ * com_O_ + v_com_W_ * t + 0.5 * kGravity_W * t * t;
  const double angle = omega_W_.norm() * t;
  const Eigen::Quaterniond spin = angle > 1e-12 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega_W_.normalized()))
                                                : Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond R_WO = (spin * X_WO_release_.rotation()).normalized();
  return Pose(com_W - R_WO * com_O_, R_WO);
}

bool TossStrategy::Act(const TrialContext& context, double t_s) {
  sim::World& world = *context.world;
  const double grip = context.grip_force_n;
  const double in_stage = t_s - stage_start_s_;
  const Pose X_WO = world.object_pose();
  // The object's velocities, from this step's pose and the last one's.
  const double dt = previous_t_s_ >= 0 ? t_s - previous_t_s_ : 0.0;
  Eigen::Vector3d v_com = Eigen::Vector3d::Zero(), omega = Eigen::Vector3d::Zero();
  if (dt > 0) {
    v_com = (X_WO * com_O_ - X_WO_previous_ * com_O_) / dt;
    const Eigen::AngleAxisd d(X_WO.rotation() * X_WO_previous_.rotation().inverse());
    omega = d.axis() * d.angle() / dt;
  }
  X_WO_previous_ = X_WO;
  previous_t_s_ = t_s;
  // The hand on the grasp point of the predicted flight, t seconds after the release.
  auto grasp_point = [&](double t) { return PredictedObject(t) * X_HO_release_.inverse().translation(); };

  switch (stage_) {
    case Stage::kThrow: {
      // Speed and spin ramp up together; the object turns with the hand about the grasp axis.
      const double s = std::min(in_stage, params_.throw_s);
      const Eigen::Vector3d p = X_WH_start_.translation() + throw_velocity_W_ * s * s / (2 * params_.throw_s);
      const double angle = spin_rad_s_ * s * s / (2 * params_.throw_s);
      const Eigen::Quaterniond R = Eigen::Quaterniond(Eigen::AngleAxisd(angle, spin_axis_W_)) * X_WH_start_.rotation();
      world.Command(0, {Pose(p, R.normalized()), grip});
      if (in_stage >= params_.throw_s) {
        // Release: open, and keep the state the flight is predicted from.
        X_WO_release_ = X_WO;
        X_WH_release_ = world.hand_pose(0);
        X_HO_release_ = X_WH_release_.inverse() * X_WO;
        v_com_W_ = v_com;
        omega_W_ = omega;
        last_turn_rad_ = 0.0;
        release_t_s_ = t_s;
        stage_ = Stage::kFlight;
        stage_start_s_ = t_s;
      }
      return true;
    }
    case Stage::kFlight: {
      const double flight = t_s - release_t_s_;
      world.Command(0, {Pose(grasp_point(flight), X_WH_release_.rotation()), 0.0});
      // Close when the observed turn in the hand, led by the pads' closing time, reaches θ.
      const double turned = PivotStrategy::TurnAboutZ(X_HO_release_, world.hand_pose(0).inverse() * X_WO);
      const double rate = dt > 0 ? (turned - last_turn_rad_) / dt : 0.0;
      last_turn_rad_ = turned;
      const bool reached = (turned + rate * params_.lead_s - target_turn_rad_) * (target_turn_rad_ < 0 ? -1.0 : 1.0) >= 0.0;
      if (reached || flight > 2 * params_.flight_s) {
        stage_ = Stage::kCatch;
        stage_start_s_ = t_s;
      }
      return true;
    }
    case Stage::kCatch: {
      // Still along the flight while the pads close, then brake from there.
      const double flight = t_s - release_t_s_;
      const Eigen::Vector3d p = grasp_point(flight);
      world.Command(0, {Pose(p, X_WH_release_.rotation()), grip});
      if (in_stage >= 0.05) {
        catch_position_W_ = p;
        catch_velocity_W_ = (grasp_point(flight + 0.001) - p) / 0.001;
        stage_ = Stage::kBrake;
        stage_start_s_ = t_s;
      }
      return true;
    }
    case Stage::kBrake: {
      // The velocity falls linearly to zero over brake_s.
      const double s = std::min(in_stage, params_.brake_s);
      const Eigen::Vector3d p = catch_position_W_ + catch_velocity_W_ * (s - s * s / (2 * params_.brake_s));
      world.Command(0, {Pose(p, X_WH_release_.rotation()), grip});
      if (in_stage >= params_.brake_s + 0.3) stage_ = Stage::kDone;
      return true;
    }
    case Stage::kDone:
      return false;
  }
  return false;
}

}  // namespace ihm::strategies
