#include "core/mesh_io.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "core/mesh.h"

namespace ihm {
namespace {

namespace fs = std::filesystem;

const fs::path kYcb = fs::path(IHM_SOURCE_ROOT) / "data" / "ycb";

int CountObjVertices(const fs::path& obj) {
  std::ifstream in(obj);
  std::string line;
  int count = 0;
  while (std::getline(in, line)) count += line.rfind("v ", 0) == 0;
  return count;
}

int CountObjFaces(const fs::path& obj) {
  std::ifstream in(obj);
  std::string line;
  int count = 0;
  while (std::getline(in, line)) count += line.rfind("f ", 0) == 0;
  return count;
}

fs::path TempFile(const std::string& name, const std::string& content) {
  const fs::path dir = fs::temp_directory_path() / "ihm_mesh_io_test";
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::ofstream(file, std::ios::binary) << content;
  return file;
}

// Every shipped scan: welding recovers exactly the OBJ's own `v` list, and the surface is closed
// (every edge shared by two triangles, counted with orientation).
TEST(LoadMesh, WeldedYcbVertexCountsEqualObjVertexCounts) {
  int objects = 0;
  for (const auto& entry : fs::directory_iterator(kYcb)) {
    const fs::path obj = entry.path() / "textured.obj";
    if (!fs::exists(obj)) continue;
    ++objects;
    MeshLoadReport report;
    const TriangleMesh mesh = LoadMesh(obj, &report);
    EXPECT_EQ(static_cast<int>(mesh.vertices.size()), CountObjVertices(obj)) << obj;
    EXPECT_EQ(static_cast<int>(mesh.faces.size()), CountObjFaces(obj)) << obj;
    EXPECT_EQ(report.degenerate_faces, 0) << obj;
    std::map<std::pair<int, int>, int> directed;
    for (const auto& f : mesh.faces) {
      for (int k = 0; k < 3; ++k) ++directed[{f[k], f[(k + 1) % 3]}];
    }
    int unmatched = 0;
    for (const auto& [edge, count] : directed) {
      const auto reverse = directed.find({edge.second, edge.first});
      unmatched += (reverse == directed.end() || reverse->second != count);
    }
    EXPECT_EQ(unmatched, 0) << obj << ": open or inconsistently oriented edges";
  }
  EXPECT_GE(objects, 12);
}

// Figures from the YCB data README (computed there independently from the OBJ files).
TEST(LoadMesh, GelatinBoxGeometryMatchesReference) {
  const TriangleMesh mesh = LoadMesh(kYcb / "009_gelatin_box" / "textured.obj");
  EXPECT_EQ(mesh.vertices.size(), 8194u);
  EXPECT_NEAR(SurfaceArea(mesh) * 1e4, 203.9, 0.05);     // cm²
  EXPECT_NEAR(EnclosedVolume(mesh) * 1e6, 173.1, 0.05);  // cm³
  const Eigen::Vector3d c = VolumeCentroid(mesh) * 1e3;  // mm
  EXPECT_NEAR(c.x(), -22.7, 0.05);
  EXPECT_NEAR(c.y(), -7.9, 0.05);
  EXPECT_NEAR(c.z(), 13.9, 0.05);
  const Eigen::AlignedBox3d box = BoundingBox(mesh);
  EXPECT_NEAR(box.sizes().x() * 1e3, 89.4, 0.05);
  EXPECT_NEAR(box.sizes().y() * 1e3, 101.1, 0.05);
  EXPECT_NEAR(box.sizes().z() * 1e3, 30.1, 0.05);
}

TEST(LoadMesh, CrackerBoxGeometryMatchesReference) {
  const TriangleMesh mesh = LoadMesh(kYcb / "003_cracker_box" / "textured.obj");
  EXPECT_NEAR(SurfaceArea(mesh) * 1e4, 1118.6, 0.05);
  EXPECT_NEAR(EnclosedVolume(mesh) * 1e6, 2173.3, 0.05);
}

TEST(LoadMesh, CoacdHullsLoadFromBinaryStl) {
  const TriangleMesh hull = LoadMesh(kYcb / "009_gelatin_box" / "collision_coacd_0.stl");
  EXPECT_EQ(hull.faces.size(), 32u);
  EXPECT_EQ(hull.vertices.size(), 18u);  // closed: V − E + F = 2 with E = 48
  EXPECT_GT(EnclosedVolume(hull), 0.0);
}

constexpr const char* kCubeObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
    "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

TEST(LoadMesh, UnitCubeInObjPlyAndStl) {
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float "
      "z\n"
      "element face 12\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
      "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n"
      "3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n";
  // ASCII STL repeats every corner: welding must bring it back to 8 vertices.
  const Eigen::Vector3d v[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int tri[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                          {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  std::string stl = "solid cube\n";
  for (const auto& t : tri) {
    stl += " facet normal 0 0 0\n  outer loop\n";
    for (int k : t) {
      stl += "   vertex " + std::to_string(v[k].x()) + " " + std::to_string(v[k].y()) + " " +
             std::to_string(v[k].z()) + "\n";
    }
    stl += "  endloop\n endfacet\n";
  }
  stl += "endsolid cube\n";
  for (const fs::path& file :
       {TempFile("cube.obj", kCubeObj), TempFile("cube.ply", ply), TempFile("cube.stl", stl)}) {
    const TriangleMesh mesh = LoadMesh(file);
    EXPECT_EQ(mesh.vertices.size(), 8u) << file;
    EXPECT_EQ(mesh.faces.size(), 12u) << file;
    EXPECT_NEAR(SurfaceArea(mesh), 6.0, 1e-12) << file;
    EXPECT_NEAR(EnclosedVolume(mesh), 1.0, 1e-12) << file;
    EXPECT_TRUE(VolumeCentroid(mesh).isApprox(Eigen::Vector3d(0.5, 0.5, 0.5), 1e-12)) << file;
  }
}

TEST(Mesh, InertiaOfABoxMatchesTheClosedForm) {
  // A 3 × 2 × 1 box of 6 kg, moved and turned: I = m/12 (b² + c², ...) on its own axes.
  TriangleMesh box = LoadMesh(TempFile("cube_inertia.obj", kCubeObj));
  for (auto& v : box.vertices) v = v.cwiseProduct(Eigen::Vector3d(3, 2, 1));
  const Eigen::Matrix3d expected = Eigen::Vector3d(5.0 / 2, 10.0 / 2, 13.0 / 2).asDiagonal();
  EXPECT_TRUE(VolumeInertia(box, 6.0).isApprox(expected, 1e-12)) << VolumeInertia(box, 6.0);
  const Pose X(Eigen::Vector3d(1, -2, 3),
               Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())));
  const Eigen::Matrix3d R = X.rotation().toRotationMatrix();
  EXPECT_TRUE(
      VolumeInertia(Transformed(box, X), 6.0).isApprox(R * expected * R.transpose(), 1e-10));
}

TEST(LoadMesh, VertexNormalsOfTheCubePointOutwards) {
  const TriangleMesh mesh = LoadMesh(TempFile("cube_normals.obj", kCubeObj));
  const auto normals = VertexNormals(mesh);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    EXPECT_GT(normals[i].dot(mesh.vertices[i] - Eigen::Vector3d(0.5, 0.5, 0.5)), 0.0);
    EXPECT_NEAR(normals[i].norm(), 1.0, 1e-12);
  }
}

// A scan's collapsed edge: two `v` entries at one position joined by a zero-length edge. The
// loader keeps them apart (by their normals), so no triangle loses a corner.
TEST(LoadMesh, CoincidentVerticesOfACollapsedEdgeStayApart) {
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 1 0\nv 0.5 0.5 1\n"
      "vn 0 0 1\nvn 1 0 0\nvn 0 1 0\nvn -1 0 0\nvn 0 0 -1\n"
      "f 1//1 2//2 3//3\nf 3//3 4//4 5//5\nf 1//1 4//4 2//2\n";
  MeshLoadReport report;
  const TriangleMesh mesh = LoadMesh(TempFile("collapsed.obj", obj), &report);
  EXPECT_EQ(mesh.vertices.size(), 5u);
  EXPECT_EQ(report.kept_coincident, 1);
  EXPECT_EQ(report.degenerate_faces, 0);
}

TEST(LoadMesh, RejectsMissingEmptyAndGarbageFiles) {
  auto message_of = [](const fs::path& file) -> std::string {
    try {
      LoadMesh(file);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  const fs::path missing = fs::temp_directory_path() / "ihm_no_such_mesh.obj";
  EXPECT_NE(message_of(missing).find("no such mesh file"), std::string::npos);
  const fs::path empty = TempFile("empty.obj", "v 0 0 0\nv 1 0 0\n");
  EXPECT_NE(message_of(empty).find("empty.obj"), std::string::npos);
  const fs::path garbage = TempFile("garbage.stl", "this is not a mesh at all\n");
  EXPECT_NE(message_of(garbage).find("garbage.stl"), std::string::npos);
}

}  // namespace
}  // namespace ihm
