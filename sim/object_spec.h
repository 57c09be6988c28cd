#pragma once
#include "core/task.h"
#include "core/task_assets.h"
#include "sim/world.h"

namespace ihm::sim {

// File name prefixes of collision hulls beside a mesh: ours (ihmbench objects --generate-hulls,
// sim/convex_decomposition.h) and the CoACD ones shipped with the YCB data.
inline constexpr const char* kGeneratedHullPrefix = "collision_ihm_";
inline constexpr const char* kCoacdHullPrefix = "collision_coacd_";

// The convex hulls beside a mesh (in the mesh frame M), sorted: the generated ones where they
// exist, else the CoACD ones.
std::vector<std::filesystem::path> CollisionHullFiles(const std::filesystem::path& mesh_file);

// The object of a task as a simulated body: its convex collision pieces (the
// collision_coacd_K.stl files beside the mesh, in the mesh frame) moved into the task frame O,
// its mass (centre and inertia from the solid the visual mesh encloses) and friction; placed at
// X_WO. Throws InputError when the mesh folder has no hulls.
ObjectBodySpec ObjectFromTask(const Task& task, const Pose& X_WO, MeshCache& meshes);

}  // namespace ihm::sim
