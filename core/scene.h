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

// Engine settings shared by every engine adapter; defaults are the ones a scene file may omit.
struct PhysicsSettings {
  double dt_s = 0.001;                                 // fixed time step (1 kHz)
  // 150: a 20 N pinch on the gelatin box creeps 0.16 mm in 5 s in Bullet, against 1.0 mm at 50.
  int solver_iterations = 150;
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};          // m/s², world frame
};

// A parallel-jaw gripper: a named preset (e.g. "yumi_smart_gripper") with optional overrides.
struct GripperSpec {
  std::string name;                       // e.g. "hand0"
  std::string preset;
  std::optional<double> max_width_m;      // finger stroke
  std::optional<double> max_force_n;      // grip force limit
  std::optional<Eigen::Vector3d> pad_size_m;
  Pose X_WMount;                          // mount (base) pose in the world frame
};

// Fixture types a scene may hold; their geometry is built by fixtures/ in each engine.
inline constexpr std::array<const char*, 7> kFixtureTypes = {
    "floor", "table", "wall", "table_edge", "peg", "corner", "ledge"};

struct FixtureSpec {
  std::string name;
  std::string type;                       // one of kFixtureTypes
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  // full extents (peg: diameter, diameter, height)
  Pose X_WF;                              // fixture frame in the world frame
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
