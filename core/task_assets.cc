#include "core/task_assets.h"

#include "core/input_error.h"
#include "core/mesh_io.h"

namespace ihm {
namespace {

std::shared_ptr<const TriangleMesh> LoadReferenced(const Task& task, MeshCache& cache,
                                                   const std::filesystem::path& written,
                                                   const std::string& field) {
  const std::filesystem::path resolved = task.ResolvePath(written);
  try {
    return cache.Get(resolved);
  } catch (const InputError& e) {
    // Re-anchor the mesh loader's message on the task file and the field that names the mesh.
    std::string problem = e.what();
    const std::string prefix = e.file() + ": ";
    if (problem.rfind(prefix, 0) == 0) problem = problem.substr(prefix.size());
    throw InputError(
        task.file.string(), field,
        "\"" + written.generic_string() + "\" (" + resolved.string() + "): " + problem);
  }
}

void CheckRegion(const Task& task, MeshCache& cache, const TriangleMesh& object,
                 const GraspSpec& grasp, const std::string& end) {
  if (!grasp.contact_region) return;
  const ContactRegion& region = *grasp.contact_region;
  const std::string field = end + ".contact_region";
  if (region.kind == ContactRegion::Kind::kMesh) {
    LoadReferenced(task, cache, region.mesh, field + ".mesh");
  } else if (region.kind == ContactRegion::Kind::kFaces) {
    for (std::size_t i = 0; i < region.faces.size(); ++i) {
      if (region.faces[i] >= static_cast<int>(object.faces.size())) {
        throw InputError(task.file.string(), field + ".faces[" + std::to_string(i) + "]",
                         "face " + std::to_string(region.faces[i]) +
                             " does not exist (the mesh has " +
                             std::to_string(object.faces.size()) + " triangles)");
      }
    }
  }
}

}  // namespace

std::shared_ptr<const TriangleMesh> MeshCache::Get(const std::filesystem::path& file) {
  const std::filesystem::path key = file.lexically_normal();
  if (const auto it = meshes_.find(key); it != meshes_.end()) return it->second;
  auto mesh = std::make_shared<const TriangleMesh>(LoadMesh(key));
  meshes_.emplace(key, mesh);
  return mesh;
}

void CheckTaskAssets(const Task& task, MeshCache& cache) {
  const auto object = LoadReferenced(task, cache, task.object.mesh, "object.mesh");
  CheckRegion(task, cache, *object, task.initial, "initial");
  CheckRegion(task, cache, *object, task.desired, "desired");
}

}  // namespace ihm
