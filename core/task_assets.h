#pragma once
#include <filesystem>
#include <map>
#include <memory>

#include "core/mesh.h"
#include "core/task.h"

namespace ihm {

// Loads each mesh file once per process run (tasks of one object share it).
class MeshCache {
 public:
  // Throws InputError naming the mesh file when it cannot be loaded.
  std::shared_ptr<const TriangleMesh> Get(const std::filesystem::path& file);

 private:
  std::map<std::filesystem::path, std::shared_ptr<const TriangleMesh>> meshes_;
};

// Checks what a task refers to: the object mesh loads and holds triangles, region meshes load,
// face indices exist. Throws InputError naming the task file, the field and the value.
void CheckTaskAssets(const Task& task, MeshCache& cache);

}  // namespace ihm
