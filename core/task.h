#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/pose.h"

namespace ihm {

inline constexpr const char* kTaskFormat = "ihmbench.task/1";

// A contact region C on the object surface: a region mesh, a set of the object mesh's triangles,
// or geodesic discs of radius_m around the grasp's listed contacts.
struct ContactRegion {
  enum class Kind { kMesh, kFaces, kAroundContacts };
  Kind kind = Kind::kFaces;
  std::filesystem::path mesh;  // kMesh: as written in the file (relative to it)
  std::vector<int> faces;      // kFaces: indices into the object mesh's triangles
  double radius_m = 0.0;       // kAroundContacts
};

// One end of a task: the hand pose X_OH (the paper's H) and/or a contact region, plus optional
// contact points p_OC in the object frame O.
struct GraspSpec {
  std::optional<Pose> X_OH;
  std::vector<Eigen::Vector3d> contacts_O;
  std::optional<ContactRegion> contact_region;
};

struct ObjectSpec {
  std::string id;              // YCB id, e.g. "009_gelatin_box"
  std::filesystem::path mesh;  // as written in the file (relative to it)
  double mass_kg = 0.0;
  double friction = 0.0;
  Pose X_MO;  // the task's object frame O in the mesh file's frame M (identity when omitted)
};

// An in-hand manipulation task (paper Sec. II-A). Level I targets H_d only, Level II C_d only,
// Level III both. Read-only once loaded.
// Where an adapted task came from (`ihmbench tasks adapt`, the paper's Sec. II-C): its source
// task's relative change T = H_d · H_i⁻¹, kept exactly (H_d = T · H_i here), for a robot whose
// initial grasp lies where the source's could not be made.
struct TaskAdaptation {
  std::string from;           // the source task's name
  std::string gripper;        // the preset whose pinches H_i and H_d are
  Pose T;                     // the source's H_d · H_i⁻¹, in O
  Pose X_OH_source;           // the source's H_i
  double distance_m = 0.0;    // ‖s_i − s_i(source)‖
  double rotation_deg = 0.0;  // the angle between the two initial hand orientations
};

struct Task {
  std::string name;
  int level = 1;
  std::string source;
  ObjectSpec object;
  GraspSpec initial;
  GraspSpec desired;
  std::string notes;
  // A planar (SE(2)) task: its change lies in the pad plane of H_i (through the hand origin,
  // normal to the closing axis z): a turn about z and a shift across it. The box2d engine runs
  // these only; docs/planar.md.
  bool planar = false;
  std::optional<TaskAdaptation> adaptation;

  // Where the task was read from; relative paths inside it resolve against its folder.
  std::filesystem::path file;

  std::filesystem::path ResolvePath(const std::filesystem::path& relative) const;
  std::filesystem::path mesh_path() const { return ResolvePath(object.mesh); }
};

// Reads and validates an ihmbench.task/1 file: JSON shape, field types, finite numbers, unit
// quaternions, level in {1, 2, 3} with the fields that level needs. Does not open the mesh; see
// ValidateTaskAssets. Throws InputError naming file, field and value.
Task ReadTask(const std::filesystem::path& file);
// The same from text already in memory; `file` names it and anchors relative paths.
Task ParseTask(const std::string& text, const std::filesystem::path& file);

// How far a change of the hand from H_i to H_d leaves H_i's pad plane: the shift along the
// closing axis z (m, signed) and the tilt of the turn away from a turn about z (rad).
struct PlanarResidual {
  double offset_m = 0.0;
  double tilt_rad = 0.0;
};
PlanarResidual PlanarResidualOf(const Pose& X_OH_i, const Pose& X_OH_d);
// What a planar task may leave out of the plane: numerical noise, no more.
inline constexpr double kPlanarOffsetTolerance_m = 0.0005;
inline constexpr double kPlanarTiltTolerance_rad = 0.5 * 3.14159265358979323846 / 180.0;

// The planar version of a task whose change lies in H_i's pad plane within max_offset_m and
// max_tilt_rad: H_d projected onto the plane (its desired contacts moved with it), planar set,
// named "planar/<name>". Throws InputError naming the task file and "desired.hand_pose" when the
// change leaves the plane by more, or the task has no H_i or H_d.
Task PlanarVersion(const Task& task, double max_offset_m, double max_tilt_rad);

// Writes `task` to `file` in the shape of formats/task.example.json (2-space indent).
void WriteTask(const Task& task, const std::filesystem::path& file);
std::string TaskToJsonText(const Task& task);

}  // namespace ihm
