#include "core/mesh_io.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "core/input_error.h"
#include "core/input_file.h"

namespace ihm {
namespace {

// Bit pattern of a float triple: welding compares positions exactly, never within a tolerance.
struct Key3 {
  std::uint32_t x, y, z;
  bool operator==(const Key3&) const = default;
};

struct Key3Hash {
  std::size_t operator()(const Key3& k) const {
    std::uint64_t h = k.x;
    h = h * 0x9E3779B97F4A7C15ull ^ k.y;
    h = h * 0x9E3779B97F4A7C15ull ^ k.z;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

Key3 BitsOf(const aiVector3D& v) {
  Key3 k{};
  std::memcpy(&k.x, &v.x, sizeof(float));
  std::memcpy(&k.y, &v.y, sizeof(float));
  std::memcpy(&k.z, &v.z, sizeof(float));
  return k;
}

struct Corner {
  aiVector3D position;
  Key3 normal_bits;
  int position_group;
  aiVector3D uv;
};

// The diffuse map of the first material that has one, relative to the mesh file.
std::filesystem::path DiffuseTexture(const aiScene& scene, const std::filesystem::path& file) {
  for (unsigned m = 0; m < scene.mNumMaterials; ++m) {
    aiString path;
    if (scene.mMaterials[m]->GetTexture(aiTextureType_DIFFUSE, 0, &path) != AI_SUCCESS) continue;
    // The YCB .mtl files end "map_Kd texture_map.png " with a space that assimp keeps.
    std::string name = path.C_Str();
    name.erase(name.find_last_not_of(" \t\r") + 1);
    if (!name.empty()) return file.parent_path() / name;
  }
  return {};
}

TexturedMesh Load(const std::filesystem::path& file, MeshLoadReport* report) {
  const std::string name = file.string();
  RequireRegularFile(file, "mesh");

  Assimp::Importer importer;
  // No vertex joining here: it would compare uv and normal too. PreTransformVertices bakes node
  // transforms of formats that have them; Triangulate splits polygons into triangles.
  const aiScene* scene = importer.ReadFile(
      name, aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) {
    throw InputError(name, "", std::string("cannot read mesh: ") + importer.GetErrorString());
  }

  // Gather the triangles' corners in file order and group them by exact position.
  std::vector<Corner> corners;
  std::unordered_map<Key3, int, Key3Hash> group_of_position;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (int k = 0; k < 3; ++k) {
        const unsigned i = face.mIndices[k];
        Corner c;
        c.position = mesh->mVertices[i];
        c.normal_bits = mesh->HasNormals() ? BitsOf(mesh->mNormals[i]) : Key3{0, 0, 0};
        const auto [it, inserted] = group_of_position.try_emplace(
            BitsOf(c.position), static_cast<int>(group_of_position.size()));
        c.position_group = it->second;
        c.uv = mesh->HasTextureCoords(0) ? mesh->mTextureCoords[0][i] : aiVector3D(0, 0, 0);
        corners.push_back(c);
      }
    }
  }
  if (corners.empty()) throw InputError(name, "", "mesh holds no triangles");

  // A position group used twice by one triangle is a collapsed edge: split it by normal there.
  std::unordered_set<int> split_groups;
  for (std::size_t f = 0; f < corners.size(); f += 3) {
    const int g0 = corners[f].position_group;
    const int g1 = corners[f + 1].position_group;
    const int g2 = corners[f + 2].position_group;
    if (g0 == g1 || g0 == g2) split_groups.insert(g0);
    if (g1 == g2) split_groups.insert(g1);
  }

  struct VertexKey {
    int group;
    Key3 normal;
    bool operator==(const VertexKey&) const = default;
  };
  struct VertexKeyHash {
    std::size_t operator()(const VertexKey& k) const {
      return Key3Hash{}(k.normal) * 31u + static_cast<std::size_t>(k.group);
    }
  };
  std::unordered_map<VertexKey, int, VertexKeyHash> vertex_of_key;

  TexturedMesh textured;
  textured.texture_file = DiffuseTexture(*scene, file);
  bool has_uv = false;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m)
    has_uv = has_uv || scene->mMeshes[m]->HasTextureCoords(0);
  if (has_uv) textured.face_uv.resize(corners.size() / 3);
  TriangleMesh& out = textured.mesh;
  out.faces.resize(corners.size() / 3);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Corner& c = corners[i];
    const bool split = split_groups.count(c.position_group) > 0;
    const VertexKey key{c.position_group, split ? c.normal_bits : Key3{0, 0, 0}};
    const auto [it, inserted] =
        vertex_of_key.try_emplace(key, static_cast<int>(out.vertices.size()));
    if (inserted) {
      out.vertices.emplace_back(c.position.x, c.position.y, c.position.z);
    }
    out.faces[i / 3][i % 3] = it->second;
    if (has_uv) textured.face_uv[i / 3][i % 3] = Eigen::Vector2f(c.uv.x, c.uv.y);
  }

  if (report != nullptr) {
    report->corners = static_cast<int>(corners.size());
    report->kept_coincident = static_cast<int>(out.vertices.size() - group_of_position.size());
    report->degenerate_faces = 0;
    for (const auto& f : out.faces) {
      if (f[0] == f[1] || f[0] == f[2] || f[1] == f[2]) ++report->degenerate_faces;
    }
  }
  return textured;
}

}  // namespace

TriangleMesh LoadMesh(const std::filesystem::path& file, MeshLoadReport* report) {
  return Load(file, report).mesh;
}

TexturedMesh LoadTexturedMesh(const std::filesystem::path& file, MeshLoadReport* report) {
  return Load(file, report);
}

void WriteStl(const TriangleMesh& mesh, const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw InputError(file.string(), "", "cannot write");
  const char header[80] = "ihmbench binary STL";
  out.write(header, sizeof header);
  const std::uint32_t count = static_cast<std::uint32_t>(mesh.faces.size());
  out.write(reinterpret_cast<const char*>(&count), sizeof count);
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    float record[12];
    const Eigen::Vector3d n = FaceNormal(mesh, f);
    for (int k = 0; k < 3; ++k) record[k] = static_cast<float>(n[k]);
    for (int corner = 0; corner < 3; ++corner) {
      for (int k = 0; k < 3; ++k)
        record[3 + 3 * corner + k] = static_cast<float>(mesh.vertices[mesh.faces[f][corner]][k]);
    }
    const std::uint16_t attributes = 0;
    out.write(reinterpret_cast<const char*>(record), sizeof record);
    out.write(reinterpret_cast<const char*>(&attributes), sizeof attributes);
  }
  if (!out) throw InputError(file.string(), "", "write failed");
}

}  // namespace ihm
