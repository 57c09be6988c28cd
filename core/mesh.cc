#include "core/mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/check.h"

namespace ihm {
namespace {

struct Corners {
  const Eigen::Vector3d& a;
  const Eigen::Vector3d& b;
  const Eigen::Vector3d& c;
};

Corners FaceCorners(const TriangleMesh& mesh, int f) {
  const auto& face = mesh.faces[f];
  return {mesh.vertices[face[0]], mesh.vertices[face[1]], mesh.vertices[face[2]]};
}

}  // namespace

Eigen::Vector3d FaceNormal(const TriangleMesh& mesh, int f) {
  const Corners t = FaceCorners(mesh, f);
  const Eigen::Vector3d n = (t.b - t.a).cross(t.c - t.a);
  const double length = n.norm();
  return length > 0.0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::Zero();
}

double FaceArea(const TriangleMesh& mesh, int f) {
  const Corners t = FaceCorners(mesh, f);
  return 0.5 * (t.b - t.a).cross(t.c - t.a).norm();
}

std::vector<Eigen::Vector3d> VertexNormals(const TriangleMesh& mesh) {
  std::vector<Eigen::Vector3d> normals(mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Corners t = FaceCorners(mesh, f);
    // The unnormalised cross product weights each face by twice its area.
    const Eigen::Vector3d weighted = (t.b - t.a).cross(t.c - t.a);
    for (int k = 0; k < 3; ++k) normals[mesh.faces[f][k]] += weighted;
  }
  for (auto& n : normals) {
    const double length = n.norm();
    if (length > 0.0) n /= length;
  }
  return normals;
}

Eigen::AlignedBox3d BoundingBox(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const auto& v : mesh.vertices) box.extend(v);
  return box;
}

double SurfaceArea(const TriangleMesh& mesh) {
  double area = 0.0;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) area += FaceArea(mesh, f);
  return area;
}

double EnclosedVolume(const TriangleMesh& mesh) {
  double six_volume = 0.0;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Corners t = FaceCorners(mesh, f);
    six_volume += t.a.dot(t.b.cross(t.c));
  }
  return six_volume / 6.0;
}

Eigen::Vector3d VolumeCentroid(const TriangleMesh& mesh) {
  double six_volume = 0.0;
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Corners t = FaceCorners(mesh, f);
    // Tetrahedron (origin, a, b, c): signed volume det/6, centroid (a + b + c) / 4.
    const double det = t.a.dot(t.b.cross(t.c));
    six_volume += det;
    weighted += det * (t.a + t.b + t.c) / 4.0;
  }
  IHM_DEMAND(six_volume != 0.0);
  return weighted / six_volume;
}

Eigen::Matrix3d VolumeInertia(const TriangleMesh& mesh, double mass_kg) {
  // Second moment ∫ x xᵀ dV as a sum of tetrahedra (origin, a, b, c): det/120 · (Σ v vᵀ + s sᵀ),
  // with det = a·(b × c) and s = a + b + c.
  double six_volume = 0.0;
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Zero();
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Corners t = FaceCorners(mesh, f);
    const double det = t.a.dot(t.b.cross(t.c));
    const Eigen::Vector3d sum = t.a + t.b + t.c;
    six_volume += det;
    second_moment += det / 120.0 *
                     (t.a * t.a.transpose() + t.b * t.b.transpose() + t.c * t.c.transpose() +
                      sum * sum.transpose());
  }
  IHM_DEMAND(six_volume != 0.0);
  const double volume = six_volume / 6.0;
  const Eigen::Vector3d c = VolumeCentroid(mesh);
  const Eigen::Matrix3d about_centroid =
      (second_moment - volume * c * c.transpose()) * (mass_kg / volume);
  return about_centroid.trace() * Eigen::Matrix3d::Identity() - about_centroid;
}

std::vector<SurfaceSample> SampleSurface(const TriangleMesh& mesh, int count,
                                         std::mt19937_64& rng) {
  std::vector<double> cumulative(mesh.faces.size());
  double total = 0.0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    cumulative[f] = total += FaceArea(mesh, static_cast<int>(f));
  std::vector<SurfaceSample> out;
  if (total <= 0.0) return out;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int i = 0; i < count; ++i) {
    const auto it = std::lower_bound(cumulative.begin(), cumulative.end(), uniform(rng) * total);
    const int f =
        static_cast<int>(std::min<std::ptrdiff_t>(it - cumulative.begin(), mesh.faces.size() - 1));
    double u = uniform(rng), v = uniform(rng);
    if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;  // fold the far half of the square onto the triangle
    const auto& face = mesh.faces[f];
    const Eigen::Vector3d& a = mesh.vertices[face[0]];
    out.push_back({a + u * (mesh.vertices[face[1]] - a) + v * (mesh.vertices[face[2]] - a), f});
  }
  return out;
}

TriangleMesh BoxSurface(const Eigen::Vector3d& size) {
  TriangleMesh box;
  for (int i = 0; i < 8; ++i) {
    box.vertices.push_back(
        0.5 * size.cwiseProduct(Eigen::Vector3d(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1)));
  }
  // Two triangles per side, counter-clockwise seen from outside.
  box.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
               {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return box;
}

TriangleMesh CylinderSurface(double diameter, double length, int sides) {
  TriangleMesh cylinder;
  const double r = diameter / 2, h = length / 2;
  for (int i = 0; i < sides; ++i) {
    const double a = 2 * std::numbers::pi * i / sides;
    cylinder.vertices.emplace_back(r * std::cos(a), r * std::sin(a), -h);
    cylinder.vertices.emplace_back(r * std::cos(a), r * std::sin(a), h);
  }
  const int bottom = 2 * sides, top = bottom + 1;
  cylinder.vertices.emplace_back(0, 0, -h);
  cylinder.vertices.emplace_back(0, 0, h);
  for (int i = 0; i < sides; ++i) {
    const int b0 = 2 * i, t0 = b0 + 1, b1 = 2 * ((i + 1) % sides), t1 = b1 + 1;
    cylinder.faces.push_back({b0, b1, t1});
    cylinder.faces.push_back({b0, t1, t0});
    cylinder.faces.push_back({bottom, b1, b0});
    cylinder.faces.push_back({top, t0, t1});
  }
  return cylinder;
}

TriangleMesh Transformed(const TriangleMesh& mesh, const Pose& X_AM) {
  TriangleMesh out = mesh;
  for (auto& v : out.vertices) v = X_AM * v;
  return out;
}

}  // namespace ihm
