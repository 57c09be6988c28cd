#pragma once
// Toss and catch (the paper's rules allow free flight caught again), in two forms.
// A turn of the grasp about its axis by θ: the hand throws the object up while spinning it about
// the grasp axis, opens, follows the grasp point along the flight predicted from the object's
// state once the pads are open (ballistic centre of mass, constant spin), and closes when the
// object has turned θ in the open hand, led by the pads' closing time. The open hand turns about
// the grasp axis in flight (and the spin is set to match) so that the object is caught with its
// centre of mass hanging below the axis: the brake's pull and its weight then put no torque on
// the pads. A turn whose spin would tumble the object (an axis off its principal ones), or swing
// it into the open hand, is regrasped instead, as below.
// Any other change of the grasp (a flip, a turn off the grasp axis, a slide along the pads) of
// 20° or 5 mm or more: the hand throws the object straight up without spin, opens, and regrasps
// it in flight: in the object's frame it backs off along its approach axis until the open hand
// clears the object, goes round it on a path OMPL plans among the object's boxes, and comes in
// along the new approach axis to the desired grasp, where it closes. The throw is as fast as
// that takes, and the throw and the flight must have room.
// Neither opens where a finger would strike the object on its way out (a part behind it), nor
// throws what the pads' friction cannot carry up at the throw's acceleration.
// Within the hardware's limits (docs/hardware.md): the throw is no faster than the arm moves, so
// the flight is no longer than that speed throws (a YuMi's 1.5 m/s: about 0.28 s); a spin's pads
// open only a few millimetres, and the catch is led by the time the finger drive takes to close
// them; a turn, a throw or a catch the arm or the fingers cannot make is infeasible, with the
// figures. A regrasp then always is: its open hand, full stroke, takes longer than any throw.
// Both then brake to rest for the final hold, lifting the object 1 cm off a fixture it still
// presses on. Neither lets the object or the hand run into a
// fixture (or another hand) they were clear of at the release: a spin that has fallen below the
// release and would carry the object into one is caught there, turned or not, and a brake that
// would run into one is made shorter, down to what the arm's force limit allows.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/pose.h"
#include "strategies/internal/motion.h"
#include "strategies/strategy.h"

namespace ihm::strategies {

class TossStrategy final : public Strategy {
 public:
  struct Params {
    // The planned time in the air: by default 0.25 s on an ideal arm, and on a real one the
    // longest its speed throws (a real finger drive and the arm's turn need all of it).
    std::optional<double> flight_s;
    double throw_s = 0.2;  // accelerating to the release speed and spin
    double lead_s = 0.02;  // closing starts this long before the turn is reached
    double brake_s = 0.4;  // from the catch to rest (shorter where that would run into a fixture)
    // Regrasps in flight:
    bool regrasp = true;  // false: only turns about the grasp axis are tossed
    double accel_m_s2 =
        8.0;  // of the hand relative to the object (slower where the wrist cannot follow the fall)
    double throw_accel_m_s2 = 12.0;       // of the throw, when flight_s's throw_s is too short
    double angular_accel_rad_s2 = 250.0;  // of the hand relative to the object
    double clearance_m = 0.008;  // between the open hand and the object's boxes, going round
    double max_flight_s = 1.2;   // a regrasp that needs longer is infeasible
    // A spin is caught with the object's centre of mass within hang_tolerance_deg of hanging below
    // the grasp axis (false: the open hand keeps its orientation, and the object is caught as it
    // turns). Caught level, a cracker box slipped back its whole quarter turn in the brake.
    bool hang_at_catch = true;
    double hang_tolerance_deg = 30.0;
  };
  explicit TossStrategy(Params params) : params_(params) {}
  static std::unique_ptr<TossStrategy> FromParams(const nlohmann::ordered_json& params,
                                                  const std::string& where);

  std::string name() const override { return "toss"; }
  std::optional<std::string> Plan(const PlanContext& context) override;
  bool Act(const Observation& now, CommandSink& commands) override;
  // For a regrasp: the planned flight, throw speed and the way round (object frame).
  nlohmann::ordered_json report() const override;

 private:
  enum class Stage { kThrow, kFlight, kCatch, kBrake, kClear, kDone };
  // What Act sees of the object each step: its pose, and its velocities from the last step's.
  struct Seen {
    double t_s = 0.0, in_stage = 0.0, dt = 0.0;
    Pose X_WO;
    Eigen::Vector3d v_com = Eigen::Vector3d::Zero(), omega = Eigen::Vector3d::Zero();
  };
  Seen See(const Observation& now);
  void Enter(Stage stage, double t_s);
  // The stages of the execution, one step each; false when done.
  bool ThrowStep(const sim::WorldView& world, CommandSink& commands, const Seen& seen);
  bool RegraspFlightStep(const sim::WorldView& world, CommandSink& commands, const Seen& seen);
  bool SpinFlightStep(const sim::WorldView& world, CommandSink& commands, const Seen& seen);
  void ReplanHandTurn(const Seen& seen, double flight, double turned);
  bool CatchStep(const sim::WorldView& world, CommandSink& commands, const Seen& seen);
  bool BrakeStep(const sim::WorldView& world, CommandSink& commands, const Seen& seen);
  bool ClearStep(CommandSink& commands, const Seen& seen);
  void Command(CommandSink& commands, const Pose& X_WH, double grip_n) const;
  // The hand on the grasp point of the predicted flight, t seconds after the release.
  Eigen::Vector3d GraspPointAt(double t) const;
  // Plans the regrasp of a change that is not a turn about the grasp axis (`why_not_turn` says
  // what it is); returns why it cannot, or nothing.
  std::optional<std::string> PlanRegrasp(const PlanContext& context, const TriangleMesh& mesh_O,
                                         const std::string& why_not_turn);
  // Sets spin_rad_s_ and hand_turn_in_flight_rad_ for a spin of the object, now at X_WO.
  void PlanSpin(const Pose& X_WO);
  // The open hand's orientation t seconds after a spin's release: turned about the spin axis,
  // smoothly, as hand_turn_in_flight_rad_ and the two after it say.
  Eigen::Quaterniond HandRotationInFlight(double t) const;
  double HandTurnAt(double t) const;  // its angle about the spin axis
  // Where the object is predicted t seconds after the release, from its state then (a spin's,
  // from its state once the pads are open).
  Pose PredictedObject(double t) const;
  // The regrasp path's hand pose in the object frame, t seconds after it starts.
  Pose RegraspAt(double t) const;
  // Why the arm cannot throw at throw_speed_m_s or follow the fall, or nothing; sets throw_s_.
  std::optional<std::string> FitThrowToTheArm(const sim::WorldView& world, double throw_speed_m_s);
  // The command for hand 0: the pose and grip, a spin's pads opened no wider than
  // spin_open_width_m_.
  sim::HandCommand CommandFor(const Pose& X_WH, double grip_n) const;
  // Whether the hand at X_WH (fingers at width_m) or the object at X_WO overlaps obstacles_W_.
  bool RunsInto(const sim::WorldView& world, const Pose& X_WH, double width_m,
                const Pose& X_WO) const;
  // Whether the throw, planned (throw_s_, throw_velocity_W_, spin_rad_s_ set), would carry the hand
  // gripping the object at X_HO into something it was clear of, at eight moments of it.
  bool ThrowRunsInto(const sim::WorldView& world, const Pose& X_HO) const;
  // From the catch (the hand at X_WH_caught, the object at X_WO, catch_position_W_ and
  // catch_velocity_W_ set) to rest: brake_s, or shorter where that would run into obstacles_W_.
  double BrakeDuration(const sim::WorldView& world, const Pose& X_WH_caught, const Pose& X_WO,
                       double mass_kg) const;

  Params params_;
  bool regrasp_ = false;  // a regrasp in flight, not a spin about the grasp axis
  Eigen::Vector3d gravity_W_ = Eigen::Vector3d::Zero();  // the scene's, from the world
  double grip_force_n_ = 0.0;                            // the trial's firm grip
  double mass_kg_ = 0.0;                                 // the object's
  double throw_s_ = 0.0;   // params_.throw_s, or longer for a faster throw than that gives
  double flight_s_ = 0.0;  // a spin's planned flight: params_.flight_s, or what the arm throws
  // How wide the pads open: a spin's a few millimetres wider than the object, where the finger
  // drive has limits (the full stroke otherwise, and for a regrasp); the time they take to
  // open that far, and to close again.
  std::optional<double> spin_open_width_m_;
  double open_s_ = 0.0, close_s_ = 0.0;
  double catch_s_ = 0.0;  // the hand stays on the flight this long while the pads close
  Stage stage_ = Stage::kThrow;
  double stage_start_s_ = 0.0;
  double target_turn_rad_ = 0.0;  // of the object in the hand frame, about z
  Eigen::Vector3d com_O_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d throw_velocity_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d spin_axis_W_ = Eigen::Vector3d::UnitZ();
  double spin_rad_s_ = 0.0;
  // A spin's open hand turns about the spin axis from hand_turn_from_rad_ at hand_turn_from_s_
  // after the release to hand_turn_in_flight_rad_ at flight_s: planned so that the object is
  // caught hanging, and planned again once the pads are open, from the spin then observed.
  double hand_turn_in_flight_rad_ = 0.0, planned_hand_turn_rad_ = 0.0;
  double hand_turn_from_rad_ = 0.0, hand_turn_from_s_ = 0.0, hand_turn_from_rate_ = 0.0;
  bool arm_limited_ = false;          // the arm has limits: the hand's turn goes on from its rate
  double arm_turn_rate_rad_s_ = 0.0;  // the arm's
  bool spin_observed_ = false;
  Pose X_WH_start_;
  Pose X_HO_throw_;  // the grasp as the throw begins
  // The release: the object's pose and velocities, and where the hand was in the object frame.
  Pose X_WO_release_, X_WH_release_, X_HO_release_;
  Eigen::Vector3d v_com_W_ = Eigen::Vector3d::Zero(), omega_W_ = Eigen::Vector3d::Zero();
  Pose X_WO_previous_;
  double previous_t_s_ = -1.0;
  double last_turn_rad_ = 0.0;
  double release_t_s_ = 0.0;
  double release_width_m_ =
      0.0;  // the pads' distance at the release: where a spin's catch closes them
  double predicted_from_s_ =
      0.0;  // after the release: when X_WO_release_, v_com_W_, omega_W_ were seen
  Eigen::Vector3d catch_position_W_ = Eigen::Vector3d::Zero(),
                  catch_velocity_W_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond catch_rotation_W_ = Eigen::Quaterniond::Identity();
  // The regrasp: the hand's way round the object (object frame, at rest at each waypoint), the
  // time each leg ends, the open width, and when the hand set off along it.
  std::vector<Pose> regrasp_OH_;
  std::vector<double> regrasp_leg_end_s_;
  double open_width_m_ = 0.0;
  double regrasp_start_s_ = -1.0;
  // Keeping clear of the fixtures (and other hands) below: the object as boxes in its frame, the
  // obstacles, whether the open hand and the object were clear of them at the release, and the
  // brake's duration (brake_s, or shorter where braking that long would run into them).
  std::vector<Box> object_boxes_O_;
  std::vector<Box> obstacles_W_;
  bool clear_at_release_ = false;
  double brake_actual_s_ = 0.0;
  // Lifting a caught object off a fixture it rests on: from where the brake ended, to where.
  Eigen::Vector3d clear_from_W_ = Eigen::Vector3d::Zero(), clear_to_W_ = Eigen::Vector3d::Zero();
};

}  // namespace ihm::strategies
