#pragma once
#include <array>
#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "core/mesh.h"

namespace ihm {

// What LoadMesh did to turn the file's corners into an indexed mesh.
struct MeshLoadReport {
  int corners = 0;           // 3 × triangles as the importer delivered them
  int kept_coincident = 0;   // extra vertices kept apart at an already used position
  int degenerate_faces = 0;  // faces left with a repeated vertex index (kept, zero area)
};

// Loads a triangle mesh (OBJ, PLY, STL, and whatever else assimp reads) in the file's frame and
// units. assimp delivers one vertex per (position, uv, normal) corner, which opens the YCB scans
// along their UV seams; the corners are therefore welded by bit-identical position. Where two
// corners of one triangle share a position (a collapsed, zero-length edge of the scan) the
// vertices there are kept apart by their normals, as the file's own `v` list keeps them, so the
// mesh stays manifold and its vertex count equals the OBJ `v` count.
// Throws InputError naming the file when it is missing, unreadable or holds no triangles.
TriangleMesh LoadMesh(const std::filesystem::path& file, MeshLoadReport* report = nullptr);

// A mesh as a renderer draws it: LoadMesh's triangles (same faces, same order, so a task's face
// indices name the same triangles) with the file's texture coordinates per corner.
struct TexturedMesh {
  TriangleMesh mesh;
  std::vector<std::array<Eigen::Vector2f, 3>> face_uv;  // per face; empty when the file has none
  std::filesystem::path texture_file;                   // the diffuse map, empty when none
};
TexturedMesh LoadTexturedMesh(const std::filesystem::path& file, MeshLoadReport* report = nullptr);

// Writes a binary STL (float32, as the format has it); throws InputError when it cannot.
void WriteStl(const TriangleMesh& mesh, const std::filesystem::path& file);

}  // namespace ihm
