#pragma once
// Pushing against the environment (the paper's extrinsic dexterity, allowed by its rules while
// the hand keeps contact): to slide the grasp by d, the hand turns the grasped object so that the
// slide direction points at a fixture's face, sets the object's end on it, loosens the grip and
// pushes on by d — the fixture holds the object while the pads slide over it — then grips again
// and backs off for the final hold. The face is a table's, ledge's or floor's top (pushed down),
// a peg's top (the hand may pass beside it), or a wall's side (pushed sideways, the closing axis
// vertical so that the lower pad carries the weight). The change must be a translation of the
// grasp whose direction leaves the fingers short of the object's far end.
// A turn of the grasp by θ about its axis is pushed the same way, but once the object stands on
// the support the hand turns about its grasp axis instead: the support's friction holds the
// object while the loosened pads turn about it.
//
// The bimanual variant ("bimanual") has no fixture: the second hand holds one finger's outer
// face up under the object as the support, its fingers open (it never closes on the object: the
// paper's rules allow a second hand that pushes with one side), and moves away afterwards.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/mesh.h"
#include "core/pose.h"
#include "strategies/motion_planner.h"
#include "strategies/strategy.h"

namespace ihm::strategies {

class PushStrategy final : public Strategy {
 public:
  struct Params {
    double lift_m = 0.1;        // straight up first, clear of any fixture
    double move_s = 1.5;        // each of: lift, turn, carry over the support
    double clearance_m = 0.01;  // above the support before lowering onto it
    double lower_speed_m_s = 0.02;
    double loose_fraction = 0.25;  // of the full grip while pushing (at least 2 N)
    // Instead, against a wall or a narrow top (a peg's), where the loosened pads must also keep
    // the object from tipping: its weight across the pads, or the small top under one point.
    double tip_loose_fraction = 0.5;
    double push_speed_m_s =
        0.005;  // at 0.01 the spatula rolled in the slipping pads and stopped short
    double tolerance_m = 0.0005;
    double margin_m = 0.05;     // from the support's edges
    double max_turn_deg = 5.0;  // the object turning this much in the hand ends the push
    // A slide: the hand may tilt about its grasp axis by up to this much, so that the object's end
    // rests on the support with the slide's line through its footprint (below).
    double max_tilt_deg = 15.0;
    // A slide whose support pushes the object's end farther beside the slide's line than the
    // support's friction can hold is infeasible: the object would turn in the loosened pads.
    // dmg turns pushes back with its next rotation and does not check it.
    bool check_support_line = true;
    // A turn on the support (the fixture pusher only):
    double turn_speed_deg_s = 20.0;  // of the hand about its grasp axis
    double turn_tolerance_deg = 1.0;
    // The support carries the object, the pads only keep it: this fraction of the gripper's
    // largest force, at least 0.5 N (YuMi 0.6 N, Franka 2.1 N; less, the Franka's pads let go).
    double turn_grip_fraction = 0.03;
    // The fixture to push against, by name; empty: the wide tops below the object (highest
    // first), then the walls facing it (nearest first), then the narrow tops, the first that can
    // carry the push and has a way there.
    std::string fixture;
  };
  enum class Pusher { kFixture, kSecondHand };
  PushStrategy(Params params, Pusher pusher) : params_(params), pusher_(pusher) {}
  static std::unique_ptr<PushStrategy> FromParams(const nlohmann::ordered_json& params,
                                                  const std::string& where,
                                                  Pusher pusher = Pusher::kFixture);

  std::string name() const override { return pusher_ == Pusher::kFixture ? "push" : "bimanual"; }
  std::optional<std::string> Plan(const PlanContext& context) override;
  bool Act(const Observation& now, CommandSink& commands) override;
  // After Plan, even one that refused for it: how far the slide's direction allows pushing before
  // the hand would meet the support (negative when not at all; 0 before Plan got that far).
  double reachable_slide_m() const { return reachable_slide_m_; }

 private:
  // Fixture: lift, travel (planned), settle, lower, ... Second hand: lift, turn, carry, lower, ...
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
  // Where hand 1 holds its pushing finger: its left finger's outer face up, centred under p_W.
  Pose SecondHandUnder(const sim::WorldView& world, const Eigen::Vector3d& p_W) const;
  bool TouchesSupport(const sim::WorldView& world) const;
  // Plans travel_WH_ from the lifted hand to above the support (OMPL, strategies/motion_planner.h);
  // returns why there is none, or nothing.
  std::string PlanTravel(const sim::WorldView& world, const TriangleMesh& mesh_H,
                         const Eigen::Vector3d& down_H, std::uint64_t seed);
  void Enter(Stage stage, double t_s) {
    stage_ = stage;
    stage_start_s_ = t_s;
  }

  Params params_;
  Pusher pusher_;
  Stage stage_ = Stage::kLift;
  double stage_start_s_ = 0.0;
  Eigen::Vector3d slide_O_ = Eigen::Vector3d::Zero();  // the hand's displacement in O, unit
  double slide_m_ = 0.0;
  double turn_rad_ = 0.0;  // a turn on the support instead of a slide (θ of H_d = H_i·Rz(θ))
  double last_turned_rad_ = 0.0, last_t_s_ = 0.0;  // the turn's last observation, for its rate
  std::vector<std::pair<double, double>>
      recent_widths_;  // a slide's (t, pads' distance), the last 0.1 s
  double reachable_slide_m_ = 0.0;
  bool hand_passes_support_ = false;  // hand 0 goes beside hand 1's fingertips, below their top
  Eigen::Vector3d s_OH_start_ = Eigen::Vector3d::Zero();  // where the hand is in O before pushing
  Eigen::Quaterniond R_OH_start_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d push_W_ = -Eigen::Vector3d::UnitZ();  // into the support's face
  Eigen::Vector3d slide_W_ =
      -Eigen::Vector3d::UnitZ();  // the way the hand moves in the push: the slide
  double support_level_m_ = 0.0;  // the support's face along push_W_
  double hand_reach_m_ = 0.0;     // the hand's farthest point along push_W_ from its origin
  double grip_force_n_ = 0.0;     // the trial's firm grip
  double loose_grip_n_ = 0.0;
  std::string support_name_;
  int support_fixture_ = -1;  // the fixture pushed against (-1: the second hand)
  Pose X_WH_start_, X_WH_lifted_, X_WH_turned_, X_WH_above_, X_WH_hold_, X_WH_hang_;
  // After a turn: the object's centre of mass, and its swing about the grasp axis (the box round
  // the axis that holds every turn of it), for turning it to hang below the axis in the air.
  Eigen::Vector3d com_O_ = Eigen::Vector3d::Zero();
  std::vector<Box> swing_load_H_;
  std::vector<Pose> travel_WH_;  // the planned way from lifted to above the support
  std::size_t travel_leg_ = 0;
  // The second hand: where it starts, waits below the support point, and pushes from, and its
  // planned way from the first to the second.
  Pose X_WH1_start_, X_WH1_below_, X_WH1_support_;
  std::vector<Pose> approach1_WH_;
};

}  // namespace ihm::strategies
