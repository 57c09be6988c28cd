#pragma once
// Small closed meshes with known geometry for tests.
#include <array>
#include <cmath>
#include <map>
#include <numbers>

#include "core/mesh.h"

namespace ihm::testing {

// The box [0, size]^3 with every face split into n × n squares (two triangles each), outward
// wound, vertices shared along the edges.
inline TriangleMesh GridBox(double size, int n) {
  TriangleMesh mesh;
  std::map<std::array<long, 3>, int> id;
  auto vertex = [&](const Eigen::Vector3d& p) {
    const std::array<long, 3> key = {std::lround(p.x() / size * n), std::lround(p.y() / size * n),
                                     std::lround(p.z() / size * n)};
    const auto [it, inserted] = id.try_emplace(key, static_cast<int>(mesh.vertices.size()));
    if (inserted) mesh.vertices.push_back(p);
    return it->second;
  };
  // Each face: origin, two in-plane axes (u × v points outward).
  const Eigen::Vector3d o(0, 0, 0), x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                                    z = Eigen::Vector3d::UnitZ();
  const std::array<std::array<Eigen::Vector3d, 3>, 6> faces = {{
      {o, y, x},
      {z, x, y},  // bottom (−z), top (+z)
      {o, x, z},
      {y, z, x},  // front (−y), back (+y)
      {o, z, y},
      {x, y, z},  // left (−x), right (+x)
  }};
  for (const auto& [origin, u, v] : faces) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        auto at = [&](int a, int b) {
          return vertex(size * (origin + u * a / double(n) + v * b / double(n)));
        };
        const int p00 = at(i, j), p10 = at(i + 1, j), p11 = at(i + 1, j + 1), p01 = at(i, j + 1);
        mesh.faces.push_back({p00, p10, p11});
        mesh.faces.push_back({p00, p11, p01});
      }
    }
  }
  return mesh;
}

// A closed prism approximating a cylinder of the given radius along z: `segments` sides, the
// side split into `rings` bands, caps fanned from their centres.
inline TriangleMesh Prism(double radius, double height, int segments, int rings) {
  TriangleMesh mesh;
  for (int r = 0; r <= rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * std::numbers::pi * s / segments;
      mesh.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), height * r / rings);
    }
  }
  auto at = [&](int r, int s) { return r * segments + ((s % segments) + segments) % segments; };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      mesh.faces.push_back({at(r, s), at(r, s + 1), at(r + 1, s + 1)});
      mesh.faces.push_back({at(r, s), at(r + 1, s + 1), at(r + 1, s)});
    }
  }
  const int bottom = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0, 0, 0);
  const int top = bottom + 1;
  mesh.vertices.emplace_back(0, 0, height);
  for (int s = 0; s < segments; ++s) {
    mesh.faces.push_back({bottom, at(0, s + 1), at(0, s)});
    mesh.faces.push_back({top, at(rings, s), at(rings, s + 1)});
  }
  return mesh;
}

// Index of the vertex nearest to p (by scan).
inline int VertexAt(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(mesh.vertices.size()); ++i) {
    if ((mesh.vertices[i] - p).norm() < (mesh.vertices[best] - p).norm()) best = i;
  }
  return best;
}

}  // namespace ihm::testing
