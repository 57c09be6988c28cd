#pragma once
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/pose.h"

namespace ihm {

inline constexpr const char* kSceneFormat = "ihmbench.scene/1";

enum class Engine { kBullet, kBox2d };
const char* EngineName(Engine engine);
// "bullet" or "box2d"; empty for any other name.
std::optional<Engine> EngineFromName(const std::string& name);
// The same, or InputError naming `file` and `field`: unknown engine "<name>" (expected ...).
Engine ParseEngineName(const std::string& name, const std::string& file, const std::string& field);

// The step and the solver effort a scene may ask for: beyond them a trial takes hours, not a
// study's minutes (a typo such as 1e-9 s or 1e6 iterations).
inline constexpr double kMinDt_s = 1e-4;
inline constexpr double kMaxDt_s = 0.01;
inline constexpr int kMaxSolverIterations = 1000;

// Engine settings shared by every engine adapter; defaults are the ones a scene file may omit.
struct PhysicsSettings {
  double dt_s = 0.001;  // fixed time step (1 kHz)
  // 30: with friction anchors the paper objects creep < 0.02 mm in 5 s (docs/simulation.md).
  int solver_iterations = 30;
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};  // m/s², world frame
  // Contact model. Margins of a few tenths of a millimetre: Bullet's default 4 cm drops a held
  // object. Spinning friction is a length (m): the torque about a contact normal is limited to it
  // times the normal force, as a pad's contact patch of that size resists twisting.
  double contact_margin_m = 0.0005;
  double spinning_friction_m = 0.002;
  // The share of a contact's penetration the Bullet solver removes per step (its contact ERP, 0.2
  // by default; docs/simulation.md has what 0.3–0.5 did before the anchors pulled at 0.8).
  double contact_erp = 0.2;
  // The share of an anchored contact's slide (its two points pulled apart along the surface) the
  // solver removes per step (Bullet's friction ERP). At Bullet's 0.2 some grasps creep along the
  // pads by millimetres in a hold; at 0.8 none of 53 measured does (docs/simulation.md).
  double friction_anchor_erp = 0.8;
  // Divergence: the trial ends as `error` when a body penetrates another deeper than this, the
  // object moves faster than max_speed_m_s or spins faster than max_spin_rad_s, or its kinetic
  // energy jumps by more than max_energy_jump_j in one step.
  double max_penetration_m = 0.01;
  double max_speed_m_s = 30.0;
  double max_spin_rad_s = 500.0;
  double max_energy_jump_j = 1.0;
  // Sleeping: once every moving body has stayed within 0.01 mm and 0.0002 rad of where it was for
  // this long under unchanged commands, the world stops integrating until a command changes (a
  // body resting in a grasp or on a table stays where it is); 0 integrates every step.
  double sleep_at_rest_s = 0.5;
  // The planar (box2d) engine's object: each convex hull's shadow on the plane with the depth it
  // spans ("shadow": every part of the object meets what it would meet in 3-D), or only the hulls'
  // cross-section in the grasp plane ("section": the object as an extruded slice). docs/planar.md.
  enum class PlanarOutline { kShadow, kSection };
  PlanarOutline planar_outline = PlanarOutline::kShadow;
};

// The arm a hand is mounted on: a named preset (e.g. "franka_panda"; by default the one its
// gripper comes on) with optional overrides of its published limits (fixtures/arm_model.h).
struct ArmSpec {
  std::string preset;               // empty: the gripper preset's usual arm
  std::optional<double> speed_m_s;  // the hand frame's Cartesian limits
  std::optional<double> accel_m_s2;
  std::optional<double> jerk_m_s3;
  std::optional<double> angular_speed_rad_s;
  std::optional<double> angular_accel_rad_s2;
  std::optional<double> angular_jerk_rad_s3;
  std::optional<double> payload_kg;
  std::optional<double> reach_m;  // from the base's origin to the hand frame's
  std::optional<Pose> X_WBase;    // where the arm stands; by default behind the hand's start
};

// A parallel-jaw gripper: a named preset (e.g. "yumi_smart_gripper") with optional overrides.
struct GripperSpec {
  std::string name;  // e.g. "hand0"
  std::string preset;
  std::optional<double> max_width_m;       // finger stroke
  std::optional<double> max_force_n;       // grip force limit
  std::optional<double> min_force_n;       // the least force a closed grip presses with
  std::optional<double> finger_speed_m_s;  // how fast the pads' distance can change
  std::optional<double> finger_accel_m_s2;
  std::optional<double> mass_kg;  // the gripper's own, part of the arm's payload
  std::optional<Eigen::Vector3d> pad_size_m;
  std::optional<double> pad_friction;
  std::optional<double> wrist_max_force_n;  // the arm's force limit at the wrist
  std::optional<double> wrist_max_torque_nm;
  Pose X_WMount;  // where a hand other than hand 0 starts, in the world frame
  ArmSpec arm;
};

// What the simulated robots can do: what the hardware they are named after can (finger and arm
// speeds, accelerations, jerks, reach, payload), or anything a strategy commands ("none": an
// idealised robot, labelled as such in every record).
enum class HardwareLimits { kHardware, kNone };
const char* HardwareLimitsName(HardwareLimits limits);  // "hardware" or "none"

// Fixture types a scene may hold; their geometry is built by fixtures/ in each engine.
inline constexpr std::array<const char*, 7> kFixtureTypes = {
    "floor", "table", "wall", "table_edge", "peg", "corner", "ledge"};

// Geometry by type (docs/simulation.md): floor, table, wall, table_edge and ledge are boxes of
// size_m centred at the fixture frame; a peg is a cylinder along the frame's z (diameter size_m.x,
// height size_m.z); a corner is two 1 cm walls meeting at the frame's origin, one along +x
// (size_m.x long), one along +y (size_m.y long), size_m.z high, standing on z = 0.
struct FixtureSpec {
  std::string name;
  std::string type;                                  // one of kFixtureTypes
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  // full extents
  Pose X_WF;                                         // fixture frame in the world frame
  double friction = 0.5;
};

// A pinhole camera looking from position_W towards target_W.
struct CameraSpec {
  std::string name;
  Eigen::Vector3d position_W = Eigen::Vector3d(0.6, -0.6, 0.5);
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d up_W = Eigen::Vector3d::UnitZ();
  double fov_y_deg = 45.0;
  int width_px = 640;
  int height_px = 480;
};

// An ihmbench.scene/1 file: engine, physics settings, grippers, fixtures and cameras. Read-only.
struct Scene {
  std::string name;
  Engine engine = Engine::kBullet;
  HardwareLimits limits = HardwareLimits::kHardware;
  PhysicsSettings physics;
  std::vector<GripperSpec> grippers;
  std::vector<FixtureSpec> fixtures;
  std::vector<CameraSpec> cameras;
  // Where the task frame O of the object is placed at setup, in the world frame.
  Pose X_WO_setup = Pose::FromTranslation({0.5, 0.0, 0.3});
  std::filesystem::path file;
};

Scene ReadScene(const std::filesystem::path& file);
Scene ParseScene(const std::string& text, const std::filesystem::path& file);
std::string SceneToJsonText(const Scene& scene);
void WriteScene(const Scene& scene, const std::filesystem::path& file);

}  // namespace ihm
