#include "core/trial_overlays.h"

namespace ihm {

std::vector<ShapePart> ReplayShapes(const LogBody& body, const std::filesystem::path& object_mesh,
                                    const Pose& X_OM) {
  std::vector<ShapePart> shapes = body.shape;
  if (body.role != BodyRole::kObject || object_mesh.empty()) return shapes;
  ShapePart mesh;
  mesh.kind = ShapePart::Kind::kMesh;
  mesh.mesh_file = object_mesh.string();
  mesh.X_BS = X_OM;
  if (shapes.empty()) shapes.push_back(mesh);
  shapes[0] = mesh;
  return shapes;
}

std::filesystem::path ReplayMeshFile(const ShapePart& part, const std::string& log_name) {
  std::filesystem::path file = part.mesh_file;
  if (file.is_relative()) file = std::filesystem::path(log_name).parent_path() / file;
  return file;
}

}  // namespace ihm
