#include "core/mesh_distance.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace ihm {
namespace {

// The angle of face f at its corner k.
double CornerAngle(const TriangleMesh& mesh, int f, int k) {
  const auto& face = mesh.faces[f];
  const Eigen::Vector3d& p = mesh.vertices[face[k]];
  const Eigen::Vector3d a = mesh.vertices[face[(k + 1) % 3]] - p;
  const Eigen::Vector3d b = mesh.vertices[face[(k + 2) % 3]] - p;
  const double na = a.norm(), nb = b.norm();
  if (na == 0.0 || nb == 0.0) return 0.0;
  return std::acos(std::clamp(a.dot(b) / (na * nb), -1.0, 1.0));
}

std::uint64_t EdgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

}  // namespace

MeshDistance::MeshDistance(TriangleMesh mesh)
    : mesh_(std::move(mesh)), bvh_(mesh_), bounds_(BoundingBox(mesh_)) {
  const int faces = static_cast<int>(mesh_.faces.size());
  face_normals_.resize(faces);
  vertex_normals_.assign(mesh_.vertices.size(), Eigen::Vector3d::Zero());
  std::unordered_map<std::uint64_t, Eigen::Vector3d> edge_sum;
  edge_sum.reserve(3 * faces / 2);
  for (int f = 0; f < faces; ++f) {
    const Eigen::Vector3d n = FaceNormal(mesh_, f);
    face_normals_[f] = n;
    const auto& face = mesh_.faces[f];
    for (int k = 0; k < 3; ++k) {
      vertex_normals_[face[k]] += CornerAngle(mesh_, f, k) * n;
      // try_emplace, not operator[]: Eigen leaves a default-constructed vector uninitialised.
      edge_sum.try_emplace(EdgeKey(face[k], face[(k + 1) % 3]), Eigen::Vector3d::Zero())
          .first->second += n;
    }
  }
  for (auto& n : vertex_normals_) n.normalize();
  edge_normals_.resize(faces);
  for (int f = 0; f < faces; ++f) {
    const auto& face = mesh_.faces[f];
    for (int k = 0; k < 3; ++k)
      edge_normals_[f][k] = edge_sum[EdgeKey(face[k], face[(k + 1) % 3])].normalized();
  }
}

// The pseudonormal of the feature of face f that holds q: a corner, an edge or the face itself,
// told apart by q's barycentric coordinates.
Eigen::Vector3d MeshDistance::PseudoNormal(int f, const Eigen::Vector3d& q) const {
  const auto& face = mesh_.faces[f];
  const Eigen::Vector3d& a = mesh_.vertices[face[0]];
  const Eigen::Vector3d v0 = mesh_.vertices[face[1]] - a, v1 = mesh_.vertices[face[2]] - a;
  const Eigen::Vector3d v2 = q - a;
  const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1);
  const double d20 = v2.dot(v0), d21 = v2.dot(v1);
  const double denom = d00 * d11 - d01 * d01;
  if (denom <= 0.0) return face_normals_[f];
  const double w1 = (d11 * d20 - d01 * d21) / denom, w2 = (d00 * d21 - d01 * d20) / denom;
  const double bary[3] = {1.0 - w1 - w2, w1, w2};
  constexpr double kOnFeature = 1e-9;
  int zeros = 0, nonzero = -1, zero = -1;
  for (int k = 0; k < 3; ++k) {
    if (bary[k] <= kOnFeature) {
      ++zeros;
      zero = k;
    } else {
      nonzero = k;
    }
  }
  if (zeros >= 2) return vertex_normals_[face[nonzero]];
  // The edge opposite corner `zero` runs from corner zero+1 to zero+2: edge index zero+1.
  if (zeros == 1) return edge_normals_[f][(zero + 1) % 3];
  return face_normals_[f];
}

std::optional<SignedSurfacePoint> MeshDistance::Closest(const Eigen::Vector3d& p_M,
                                                        double max_distance) const {
  const auto hit = bvh_.Closest(mesh_, p_M, max_distance);
  if (!hit) {
    if (!bounds_.contains(p_M)) return std::nullopt;
    // Deeper than max_distance or farther outside: a ray tells which. It leaves a closed mesh
    // through a face it meets from behind.
    const Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
    const auto exit = bvh_.FirstHit(mesh_, p_M, direction);
    if (!exit || face_normals_[exit->face].dot(direction) <= 0.0) return std::nullopt;
    return SignedSurfacePoint{p_M + exit->t * direction, face_normals_[exit->face], -max_distance};
  }
  SignedSurfacePoint out;
  out.point = hit->point;
  out.normal = PseudoNormal(hit->face, hit->point);
  out.distance = (p_M - hit->point).dot(out.normal) < 0.0 ? -hit->distance : hit->distance;
  return out;
}

}  // namespace ihm
