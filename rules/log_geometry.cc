#include "rules/log_geometry.h"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <mutex>
#include <sstream>
#include <unordered_map>

#include "core/input_error.h"
#include "core/mesh_io.h"

namespace ihm::rules {
namespace {

// A point on a solid's surface that gaps are measured from, with its outward normal.
struct Probe {
  Eigen::Vector3d point;
  Eigen::Vector3d normal;
};

// Edges longer than this get probes along them, this far apart: two flat faces that cross edge on
// edge meet between vertices.
constexpr double kEdgeProbeSpacing_m = 0.002;
// At most this many probes per edge, so a 4 m floor's edges do not cost 2000 each.
constexpr int kMaxProbesPerEdge = 64;

// Faces whose normals agree this closely are one flat face.
constexpr double kFlatEdgeCos = 0.9999;

std::uint64_t EdgeKey(int a, int b) {
  return (std::uint64_t(std::uint32_t(std::min(a, b))) << 32) | std::uint32_t(std::max(a, b));
}

// One shape part's surface, shared by every body that has the same mesh or primitive.
struct SolidShape {
  explicit SolidShape(TriangleMesh mesh) : surface(std::move(mesh)) {
    const TriangleMesh& m = surface.mesh();
    probes_by_face.resize(m.faces.size());
    std::vector<bool> vertex_taken(m.vertices.size(), false);
    // Each edge once, probed only where its faces meet at an angle: a flat face's diagonal lies
    // inside it, where the other solid's vertices already probe.
    std::unordered_map<std::uint64_t, std::pair<int, int>> edge_faces;  // the first two faces
    for (int f = 0; f < static_cast<int>(m.faces.size()); ++f) {
      for (int k = 0; k < 3; ++k) {
        auto [it, added] =
            edge_faces.try_emplace(EdgeKey(m.faces[f][k], m.faces[f][(k + 1) % 3]), f, -1);
        if (!added && it->second.second < 0) it->second.second = f;
      }
    }
    std::unordered_map<std::uint64_t, bool> edge_taken;
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
      const auto& face = m.faces[f];
      const Eigen::Vector3d face_normal = FaceNormal(m, static_cast<int>(f));
      for (int k = 0; k < 3; ++k) {
        const int a = face[k], b = face[(k + 1) % 3];
        if (!vertex_taken[a]) {
          vertex_taken[a] = true;
          probes_by_face[f].push_back({m.vertices[a], surface.vertex_normals()[a]});
        }
        const std::uint64_t key = EdgeKey(a, b);
        if (edge_taken[key]) continue;
        edge_taken[key] = true;
        const int other = edge_faces[key].second;
        if (other >= 0 && FaceNormal(m, other).dot(face_normal) > kFlatEdgeCos) continue;
        const Eigen::Vector3d ab = m.vertices[b] - m.vertices[a];
        // In double before the cast: a fuzzed 1e300 m box must not overflow the int.
        const int n =
            static_cast<int>(std::min<double>(kMaxProbesPerEdge, ab.norm() / kEdgeProbeSpacing_m));
        for (int i = 1; i < n; ++i)
          probes_by_face[f].push_back({m.vertices[a] + ab * (double(i) / n), face_normal});
      }
    }
  }
  MeshDistance surface;
  std::vector<std::vector<Probe>> probes_by_face;
};

// Meshes are loaded once per process: checking a sweep's logs meets the same object many times.
std::shared_ptr<const SolidShape> CachedShape(const std::string& key,
                                              const std::function<TriangleMesh()>& make) {
  static std::mutex mutex;
  static std::unordered_map<std::string, std::weak_ptr<const SolidShape>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto shape = cache[key].lock()) return shape;
  auto shape = std::make_shared<const SolidShape>(make());
  cache[key] = shape;
  return shape;
}

Eigen::AlignedBox3d TransformedBox(const Eigen::AlignedBox3d& box, const Pose& X_AB) {
  Eigen::AlignedBox3d out;
  for (int i = 0; i < 8; ++i) {
    out.extend(X_AB * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i)));
  }
  return out;
}

Eigen::AlignedBox3d Inflated(Eigen::AlignedBox3d box, double by) {
  box.min().array() -= by;
  box.max().array() += by;
  return box;
}

std::string ShapeKey(const ShapePart& part, const std::filesystem::path& file) {
  std::ostringstream key;
  key.precision(17);
  switch (part.kind) {
    case ShapePart::Kind::kBox:
      key << "box " << part.box_size_m.transpose();
      break;
    case ShapePart::Kind::kCylinder:
      key << "cylinder " << part.cylinder_diameter_m << ' ' << part.cylinder_length_m;
      break;
    case ShapePart::Kind::kMesh:
      key << "mesh " << file.string();
      break;
  }
  return key.str();
}

}  // namespace

struct LogGeometry::Solid {
  std::shared_ptr<const SolidShape> shape;
  Pose X_BS;  // the part in its body
};

namespace {

// The gap of the object's part A to a body's part B, measured from the probes of each that lie
// within max_m of the other's bounds; *best keeps the smallest.
void PartGap(const LogGeometry::Solid& a, const Pose& X_WA, const LogGeometry::Solid& b,
             const Pose& X_WB, double max_m, std::optional<BodyGap>* best) {
  const MeshDistance& sa = a.shape->surface;
  const MeshDistance& sb = b.shape->surface;
  const Pose X_AB = X_WA.inverse() * X_WB;
  const Pose X_BA = X_AB.inverse();
  const Eigen::AlignedBox3d b_in_a = Inflated(TransformedBox(sb.bounds(), X_AB), max_m);
  if (!b_in_a.intersects(sa.bounds())) return;
  const Eigen::AlignedBox3d a_in_b = Inflated(TransformedBox(sa.bounds(), X_BA), max_m);
  const Eigen::Matrix3d R_WA = X_WA.rotation().toRotationMatrix();
  auto keep = [&](double gap, const Eigen::Vector3d& point_A, const Eigen::Vector3d& normal_A) {
    if (*best && (*best)->gap_m <= gap) return;
    *best = BodyGap{gap, X_WA * point_A, -(R_WA * normal_A)};
  };
  // No probe measures deeper than the reach: once one has, the gap is known.
  auto overlap_at_reach = [&] { return *best && (*best)->gap_m <= -max_m; };
  std::vector<int> faces;
  // A's probes against B's surface.
  sa.bvh().Overlapping(b_in_a, &faces);
  const Eigen::AlignedBox3d b_near = Inflated(sb.bounds(), max_m);
  for (int f : faces) {
    for (const Probe& probe : a.shape->probes_by_face[f]) {
      const Eigen::Vector3d p_B = X_BA * probe.point;
      if (!b_near.contains(p_B)) continue;
      if (const auto hit = sb.Closest(p_B, max_m)) keep(hit->distance, probe.point, probe.normal);
      if (overlap_at_reach()) return;
    }
  }
  // B's probes against A's surface.
  faces.clear();
  sb.bvh().Overlapping(a_in_b, &faces);
  const Eigen::AlignedBox3d a_near = Inflated(sa.bounds(), max_m);
  for (int f : faces) {
    for (const Probe& probe : b.shape->probes_by_face[f]) {
      const Eigen::Vector3d q_A = X_AB * probe.point;
      if (!a_near.contains(q_A)) continue;
      if (const auto hit = sa.Closest(q_A, max_m)) keep(hit->distance, hit->point, hit->normal);
      if (overlap_at_reach()) return;
    }
  }
}

}  // namespace

LogGeometry::LogGeometry(const LogHeader& header, const std::string& log_name,
                         const std::filesystem::path& log_dir) {
  for (std::size_t i = 0; i < header.bodies.size(); ++i) {
    const LogBody& body = header.bodies[i];
    std::vector<Solid> solids;
    for (std::size_t k = 0; k < body.shape.size(); ++k) {
      const ShapePart& part = body.shape[k];
      std::filesystem::path file = part.mesh_file;
      if (part.kind == ShapePart::Kind::kMesh && file.is_relative()) file = log_dir / file;
      auto make = [&]() -> TriangleMesh {
        switch (part.kind) {
          case ShapePart::Kind::kBox:
            return BoxSurface(part.box_size_m);
          case ShapePart::Kind::kCylinder:
            return CylinderSurface(part.cylinder_diameter_m, part.cylinder_length_m);
          case ShapePart::Kind::kMesh:
            break;
        }
        try {
          return LoadMesh(file);
        } catch (const InputError& e) {
          throw InputError(
              log_name, "bodies[" + std::to_string(i) + "].shape[" + std::to_string(k) + "].mesh",
              e.what());
        }
      };
      solids.push_back({CachedShape(ShapeKey(part, file), make), part.X_BS});
    }
    if (solids.empty()) {
      if (body.role != BodyRole::kObject) unmeasured_.push_back(body.name);
      continue;
    }
    solids_[body.name] = std::move(solids);
  }
  for (const auto& body : header.bodies) {
    if (body.role == BodyRole::kObject && solids_.count(body.name)) object_ = &solids_[body.name];
  }
  if (object_ == nullptr) {
    unmeasured_.clear();
    for (const auto& body : header.bodies)
      if (body.role != BodyRole::kObject) unmeasured_.push_back(body.name);
  }
}

LogGeometry::~LogGeometry() = default;

bool LogGeometry::Measures(const std::string& body) const {
  return object_ != nullptr && solids_.count(body) > 0 && &solids_.at(body) != object_;
}

std::optional<BodyGap> LogGeometry::Gap(const std::string& body, const Pose& X_WO, const Pose& X_WB,
                                        double max_m) const {
  std::optional<BodyGap> best;
  if (!Measures(body)) return best;
  for (const Solid& a : *object_) {
    for (const Solid& b : solids_.at(body))
      PartGap(a, X_WO * a.X_BS, b, X_WB * b.X_BS, max_m, &best);
  }
  if (best && best->gap_m > max_m) best.reset();
  return best;
}

}  // namespace ihm::rules
