#pragma once
// Gravity pivoting: the object turns about the axis through the finger pads (the hand's z)
// while the grip is loosened, pulled round by its own weight, and the grip closes again when the
// observed angle reaches the target.
//
// The change it attempts: H_d = H_i · Rz(θ) (a turn about the closing axis, the contacts kept;
// tolerances 5° off the axis, 5 mm of translation), with the centre of mass at least
// `min_lever_m` off the grasp axis. Plan: the hand turns (object gripped) so that its closing
// axis is horizontal and the object's centre of mass lies level with it, a quarter turn from
// hanging, on the side the turn goes (for turns up to 90°; beyond, where it hangs once turned);
// then the grip loosens to what keeps the object from sliding along the pads
// (`loose_factor` × weight / (2 μ)), gravity swings the object towards that equilibrium, and the
// grip closes when the angle, led by 5 ms of its rate, is within `tolerance_deg` of the target
// (or past it), or the swing stops.
// Then the hand turns (gripped) so that the object hangs below the grasp axis, its weight
// putting no torque on the pads during the final hold.
// A turn larger than `max_swing_deg` is made in equal swings, the hand turned level again
// between them.
// Turns larger than `max_turn_deg` are infeasible: the object turns about the pad contact that
// carries it, off the hand's axis, and the miss grows as 2 sin(θ/2) times that offset (the
// gelatin box's quarter turn ended 1.5 cm off H_d).
// Parameters (JSON, all optional): reorient_s 1.5, loose_factor 1.2, tolerance_deg 1.0,
// max_swing_s 4.0, min_lever_m 0.01, swing_grip "weight" (or "load", below), max_swing_deg 60,
// max_turn_deg 60.
#include <optional>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "strategies/strategy.h"

namespace ihm::strategies {

class PivotStrategy final : public Strategy {
 public:
  struct Params {
    double reorient_s = 1.5;
    double loose_factor = 1.2;
    double tolerance_deg = 1.0;
    double max_swing_s = 4.0;
    double min_lever_m = 0.01;
    // The grip in the swing: "weight" holds loose_factor × weight / (2 μ) throughout; "load"
    // grows it with the swing's centripetal pull, loose_factor × m (g + ω² r) / (2 μ) at the
    // observed rate ω and lever r, so the object does not slide out along the pads.
    std::string swing_grip = "weight";
    // A larger turn is made in equal swings of at most this, each started level with the axis:
    // one long swing gathers speed, and its pull along the pads slides the object out.
    double max_swing_deg = 60.0;
    // Falling out rather than swinging: no finger contact carries the object while its point at
    // the hand's axis moves faster than this, five steps in a row. The grip then closes at once,
    // the turn short but the object kept (the fork and the toy airplane fell at 60° and 90°).
    double max_fall_m_s = 0.1;
    // The largest turn attempted (see above): the suite's 60° turns end 0.3–1.0 cm off, its
    // quarter turns 0.9–2.7 cm.
    double max_turn_deg = 60.0;
  };
  explicit PivotStrategy(Params params) : params_(params) {}
  static std::unique_ptr<PivotStrategy> FromParams(const nlohmann::ordered_json& params,
                                                   const std::string& where);

  std::string name() const override { return "pivot"; }
  std::optional<std::string> Plan(const PlanContext& context) override;
  bool Act(const Observation& now, CommandSink& commands) override;
  // What it planned (the turn, its swings, the lever and loosened grip) and, per swing, the turn
  // aimed at, the turn made and why the swing stopped; the turn made in all.
  nlohmann::ordered_json report() const override;

  // The turn the object has made relative to the hand about the hand's z axis since `X_HO_start`
  // (radians, right-handed about z).
  static double TurnAboutZ(const Pose& X_HO_start, const Pose& X_HO_now);

 private:
  enum class Stage { kReorient, kSwing, kRegrip, kNextSwing, kHang, kDone };
  // Where the hand turns, gripped, so that the object's centre of mass lies level with the grasp
  // axis a quarter turn ahead of where it is (`turn_rad`'s way), from its pose X_WH.
  Pose LevelForSwing(const Pose& X_WH, const Pose& X_HO, double turn_rad) const;
  // Whether the object is falling out of the loosened pads rather than swinging in them (see
  // Params::max_fall_m_s); called every swing step.
  bool FallingOut(const sim::WorldView& world, const Pose& X_HO, double t_s);
  // The stages of the execution that take more than a line; false when done.
  void StartSwing(const Pose& X_HO, double t_s);
  bool SwingStep(const sim::WorldView& world, CommandSink& commands, const Pose& X_HO, double t_s);
  bool RegripStep(CommandSink& commands, const Pose& X_HO, double t_s);
  Params params_;
  Stage stage_ = Stage::kReorient;
  double target_turn_rad_ = 0.0;              // of the object relative to the hand: −θ
  Pose X_WH_start_, X_WH_pivot_, X_WH_hang_;  // at the start, turned for the swing, for the hold
  std::vector<Pose> approach_WH_;             // the planned way from the start to X_WH_pivot_
  std::size_t approach_leg_ = 0;
  Eigen::Vector3d com_O_ = Eigen::Vector3d::Zero();
  Pose X_HO_start_;                // when the current swing started
  Pose X_HO_first_;                // when the first swing started
  int swings_left_ = 1;            // including the current one
  double swing_target_rad_ = 0.0;  // of the current swing
  Pose X_WH_next_;                 // turned for the next swing
  double grip_force_n_ = 0.0;      // the trial's firm grip
  double loose_grip_n_ = 0.0;
  double grip_per_accel_n_ = 0.0;  // loose_factor × m / (2 μ): grip per m/s² the pads must carry
  double lever_m_ = 0.0;           // the centre of mass off the grasp axis
  double stage_start_s_ = 0.0;
  double last_turn_rad_ = 0.0;
  double last_t_s_ = 0.0;
  double still_since_s_ = -1.0;
  Pose X_HO_last_;  // last swing step's, for FallingOut
  int unloaded_steps_ = 0;
  struct SwingDone {
    double aimed_rad, turned_rad, duration_s;
    std::string stopped;
  };
  std::vector<SwingDone> swings_done_;
  int swings_planned_ = 0;
  std::optional<double> turned_rad_;  // of the object in the hand, all swings, once held again
};

}  // namespace ihm::strategies
