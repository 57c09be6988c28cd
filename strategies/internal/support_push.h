#pragma once
// What push (strategies/push_strategy.h) and bimanual (strategies/bimanual_strategy.h) share: a
// slide of the grasp along the pads (or, for push, a turn about the grasp axis) made by setting
// the object's end on a support, loosening the grip and moving the hand on while the support
// holds the object. The plan works out the grasp's geometry; each strategy picks its support and
// the way there (PlanSupport); the execution is one sequence of stages for both.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/mesh.h"
#include "core/pose.h"
#include "strategies/internal/param_reader.h"
#include "strategies/motion_planner.h"
#include "strategies/strategy.h"

namespace ihm::strategies::internal {

struct PushParams {
  double lift_m = 0.1;        // straight up first, clear of any fixture
  double move_s = 1.5;        // each of: lift, turn, carry over the support
  double clearance_m = 0.01;  // above the support before lowering onto it
  double lower_speed_m_s = 0.02;
  double loose_fraction = 0.25;  // of the full grip while pushing (at least 2 N)
  // Instead, against a wall or a narrow top (a peg's), where the loosened pads must also keep the
  // object from tipping: its weight across the pads, or the small top under one point.
  double tip_loose_fraction = 0.5;
  double push_speed_m_s = 0.005;  // at 0.01 the spatula rolled in the slipping pads
  double tolerance_m = 0.0005;
  double margin_m = 0.05;     // from the support's edges
  double max_turn_deg = 5.0;  // the object turning this much in the hand ends the push
  // A slide: the hand may tilt about its grasp axis by up to this much, so that the object's end
  // rests on the support with the slide's line through its footprint.
  double max_tilt_deg = 15.0;
  // A slide whose support pushes the object's end farther beside the slide's line than the
  // support's friction can hold is infeasible: the object would turn in the loosened pads. dmg
  // turns pushes back with its next rotation and does not check it.
  bool check_support_line = true;
  // A turn on the support (push only):
  double turn_speed_deg_s = 20.0;  // of the hand about its grasp axis
  double turn_tolerance_deg = 1.0;
  // The support carries the object, the pads only keep it: this fraction of the gripper's largest
  // force, at least 0.5 N (YuMi 0.6 N, Franka 2.1 N; less, the Franka's pads let go).
  double turn_grip_fraction = 0.03;
};

// Reads the parameters push and bimanual both take; throws InputError naming `where` and the field.
PushParams ReadPushParams(ParamReader& read, const std::string& where);

class SupportPush : public Strategy {
 public:
  std::optional<std::string> Plan(const PlanContext& context) final;
  bool Act(const Observation& now, CommandSink& commands) final;
  // After Plan, even one that refused for it: how far the slide's direction allows pushing before
  // the hand would meet the support (negative when not at all; 0 before Plan got that far).
  double reachable_slide_m() const { return reachable_slide_m_; }

 protected:
  explicit SupportPush(PushParams params) : params_(params) {}

  // push: lift, travel (planned), settle, lower, ...; bimanual: lift, turn, carry, lower, ...
  enum class Stage {
    kLift,
    kTravel,
    kSettle,
    kTurn,
    kCarry,
    kLower,
    kLoosen,
    kPush,
    kGrip,
    kRaise,
    kHang,
    kDone
  };
  // The grasp and the hand as the plan sees them before a support is chosen, in the hand frame H
  // at the initial grasp.
  struct Geometry {
    TriangleMesh mesh_H;
    const fixtures::GripperModel* gripper = nullptr;
    double width_m = 0.0;              // the pads' distance now
    Eigen::Vector3d down_in_plane;     // what points into the support's face
    Eigen::Vector3d slide_in_plane;    // the way the hand moves in the push
    Eigen::Vector3d low_H;             // the object's end that is set on the support
    double object_reach_m = 0.0;       // the object's farthest point along down_in_plane
    double hand_reach_m = 0.0;         // the hand's
    double off_line_m = 0.0;           // the slide's line beside the end's footprint
    bool clears_support_plane = true;  // the hand stays short of the support's plane
    std::string hand_meets_support;    // why the hand would land on a wide support
  };

  // Whether the change may be a turn about the grasp axis on the support (push: on a wide top).
  virtual bool TurnsOnSupport() const = 0;
  // Chooses the support and the hand's poses and ways to it; why it cannot, or "".
  virtual std::string PlanSupport(const PlanContext& context, const Geometry& geometry) = 0;
  // Whether the loosened pads must keep the object from tipping (a wall, a narrow top).
  virtual bool SupportMayTip() const = 0;
  virtual bool TouchesSupport(const sim::WorldView& world) const = 0;
  virtual Stage AfterLift() const = 0;
  // Every step, before hand 0's command: what the other hands do (bimanual's support).
  virtual void CommandSupport(CommandSink& commands, double in_stage) const {
    (void)commands;
    (void)in_stage;
  }

  // For PlanSupport: up, then turned so that the slide points into the support's face.
  void LiftAndTurn(const Eigen::Quaterniond& R_WH_push);
  // Whether hand 0, lowered onto the support and pushed on by the slide, clears the support's
  // boxes: past a narrow support's top, it passes beside it.
  bool EndsClearOf(const Geometry& geometry, const std::vector<Box>& support_W) const;
  // Why a support of this friction would turn the object in the loosened pads, or "".
  std::string TurnsInPads(const Task& task, const Geometry& geometry,
                          double support_friction) const;
  static constexpr double kSupportGap_m = 0.003;  // left between hand and support after the push

  PushParams params_;
  Stage stage_ = Stage::kLift;
  double stage_start_s_ = 0.0;
  void Enter(Stage stage, double t_s) {
    stage_ = stage;
    stage_start_s_ = t_s;
  }
  Eigen::Vector3d slide_O_ = Eigen::Vector3d::Zero();  // the hand's displacement in O, unit
  double slide_m_ = 0.0;
  double turn_rad_ = 0.0;  // a turn on the support instead of a slide (θ of H_d = H_i·Rz(θ))
  double last_turned_rad_ = 0.0, last_t_s_ = 0.0;  // the turn's last observation, for its rate
  std::vector<std::pair<double, double>> recent_widths_;  // a slide's (t, pads' distance), 0.1 s
  double reachable_slide_m_ = 0.0;
  bool hand_passes_support_ = false;  // hand 0 goes beside a narrow support, below its top
  Eigen::Vector3d s_OH_start_ = Eigen::Vector3d::Zero();  // where the hand is in O before pushing
  Eigen::Quaterniond R_OH_start_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d push_W_ = -Eigen::Vector3d::UnitZ();   // into the support's face
  Eigen::Vector3d slide_W_ = -Eigen::Vector3d::UnitZ();  // the way the hand moves in the push
  double support_level_m_ = 0.0;                         // the support's face along push_W_
  double hand_reach_m_ = 0.0;  // the hand's farthest point along push_W_ from its origin
  double grip_force_n_ = 0.0;  // the trial's firm grip
  double loose_grip_n_ = 0.0;
  std::string support_name_;
  Pose X_WH_start_, X_WH_lifted_, X_WH_turned_, X_WH_above_, X_WH_hold_, X_WH_hang_;
  // After a turn: the object's centre of mass, and its swing about the grasp axis (the box round
  // the axis that holds every turn of it), for turning it to hang below the axis in the air.
  Eigen::Vector3d com_O_ = Eigen::Vector3d::Zero();
  std::vector<Box> swing_load_H_;
  std::vector<Pose> travel_WH_;  // push's planned way from lifted to above the support
  std::size_t travel_leg_ = 0;

 private:
  // The change: a slide along the pads, or a turn on the support; why neither, or "".
  std::string PlanChange(const Task& task);
  Geometry PlanGeometry(const PlanContext& context);
  void AimSlide(const Pose& X_OH_i, Geometry& g);
  void AimTurn(const Pose& X_OH_i, Geometry& g);
  bool TurnStep(const sim::WorldView& world, CommandSink& commands, double t_s);
  bool SlideStep(const sim::WorldView& world, CommandSink& commands, double t_s);
  Eigen::Vector3d slide_H_ = Eigen::Vector3d::Zero();  // a slide's displacement, in H
};

}  // namespace ihm::strategies::internal
