#include "sim/object_spec.h"

#include <algorithm>

#include "core/input_error.h"

namespace ihm::sim {

std::vector<std::filesystem::path> CollisionHullFiles(const std::filesystem::path& mesh_file) {
  for (const char* prefix : {kGeneratedHullPrefix, kCoacdHullPrefix}) {
    std::vector<std::filesystem::path> hull_files;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(mesh_file.parent_path(), ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind(prefix, 0) == 0 && entry.path().extension() == ".stl")
        hull_files.push_back(entry.path());
    }
    // Numerically: collision_ihm_10 after collision_ihm_9.
    std::sort(hull_files.begin(), hull_files.end(), [](const auto& a, const auto& b) {
      const std::string sa = a.stem().string(), sb = b.stem().string();
      return sa.size() != sb.size() ? sa.size() < sb.size() : sa < sb;
    });
    if (!hull_files.empty()) return hull_files;
  }
  return {};
}

ObjectBodySpec ObjectFromTask(const Task& task, const Pose& X_WO, MeshCache& meshes) {
  ObjectBodySpec body;
  body.mass_kg = task.object.mass_kg;
  body.friction = task.object.friction;
  body.X_WO = X_WO;
  const std::vector<std::filesystem::path> hull_files = CollisionHullFiles(task.mesh_path());
  if (hull_files.empty()) {
    throw InputError(task.file.string(), "object.mesh",
                     "no collision hulls (collision_ihm_K.stl or collision_coacd_K.stl) beside " +
                         task.mesh_path().string());
  }
  const Pose X_OM = task.object.X_MO.inverse();
  // Mass and inertia from the visual mesh, the object's actual shape; the hulls only collide.
  const TriangleMesh visual_O = Transformed(*meshes.Get(task.mesh_path()), X_OM);
  if (EnclosedVolume(visual_O) > 0.0) {
    body.com_O = VolumeCentroid(visual_O);
    body.inertia_O = VolumeInertia(visual_O, body.mass_kg);
  }
  for (const auto& file : hull_files) {
    body.hulls_O.push_back(Transformed(*meshes.Get(file), X_OM));
  }
  return body;
}

}  // namespace ihm::sim
