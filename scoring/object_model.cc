#include "scoring/object_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>

#include "core/mesh_query.h"
#include "scoring/internal/cgal_geodesics.h"
#include "scoring/triangle_contact.h"

namespace ihm::scoring {
namespace {

// Heat-method distances are trusted to within this much when picking the reached vertices that
// could hold the maximum: relative, plus an absolute floor of a few edge lengths for short
// distances, where the heat method's smoothing (its time step is the mean edge length squared)
// dominates (on the spatula a 2.4 mm distance came out as 1.6 mm).
constexpr double kHeatRelativeSlack = 0.3;
constexpr double kHeatAbsoluteSlackEdges = 2.5;
// The first patch's radius over the heat estimate (the heat method mostly underestimates by a
// few percent; LocalExact certifies or redoes).
constexpr double kPatchMargin = 0.05;
// Reached vertices refined together share one patch: they lie within this of the group's first.
constexpr double kGroupSpread_m = 0.01;

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int i) { return parent[i] == i ? i : parent[i] = Find(parent[i]); }
  void Join(int a, int b) { parent[Find(a)] = Find(b); }
};

// The faces of `mesh` that keep(face) accepts (the core), plus every face around a core vertex, as
// a mesh of their own. The extra ring keeps each core vertex off the patch's border: CGAL's
// shortest paths misbehave for sources and targets on a border (CGAL issues 6681, 8499).
// *local_of maps the mesh's vertex ids to the patch's (-1 off the patch); *core flags, per mesh
// vertex, the corners of core faces.
template <typename Keep>
TriangleMesh ExtractPatch(const TriangleMesh& mesh,
                          const std::vector<std::vector<int>>& faces_of_vertex, Keep keep,
                          std::vector<int>* local_of, std::vector<char>* core) {
  local_of->assign(mesh.vertices.size(), -1);
  core->assign(mesh.vertices.size(), 0);
  std::vector<char> taken(mesh.faces.size(), 0);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!keep(mesh.faces[f])) continue;
    for (int v : mesh.faces[f]) (*core)[v] = 1;
  }
  TriangleMesh patch;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!(*core)[v]) continue;
    for (int f : faces_of_vertex[v]) {
      if (taken[f]) continue;
      taken[f] = 1;
      std::array<int, 3> local{};
      for (int k = 0; k < 3; ++k) {
        int& id = (*local_of)[mesh.faces[f][k]];
        if (id < 0) {
          id = static_cast<int>(patch.vertices.size());
          patch.vertices.push_back(mesh.vertices[mesh.faces[f][k]]);
        }
        local[k] = id;
      }
      patch.faces.push_back(local);
    }
  }
  return patch;
}

}  // namespace

const char* GeodesicMethodName(GeodesicMethod method) {
  switch (method) {
    case GeodesicMethod::kExact:
      return "exact";
    case GeodesicMethod::kHeat:
      return "heat";
    case GeodesicMethod::kHeatUnrefined:
      return "heat-unrefined";
  }
  return "?";
}

ObjectModel::ObjectModel(const TriangleMesh& mesh_M, const Pose& X_MO)
    : mesh_O_(Transformed(mesh_M, X_MO.inverse())), vertex_index_({}), face_index_(mesh_O_) {
  // Merge bit-identical positions for the geodesic mesh (and for G_min, which counts them once).
  std::map<std::array<double, 3>, int> id_of_position;
  geodesic_of_vertex_.resize(mesh_O_.vertices.size());
  for (std::size_t i = 0; i < mesh_O_.vertices.size(); ++i) {
    const auto& v = mesh_O_.vertices[i];
    const auto [it, inserted] = id_of_position.try_emplace(
        {v.x(), v.y(), v.z()}, static_cast<int>(geodesic_mesh_.vertices.size()));
    if (inserted) {
      geodesic_mesh_.vertices.push_back(v);
      vertices_of_geodesic_.emplace_back();
    }
    geodesic_of_vertex_[i] = it->second;
    vertices_of_geodesic_[it->second].push_back(static_cast<int>(i));
  }
  // A scan's zero-length edge collapses its two zero-area triangles and folds two neighbours
  // onto each other (a flat pocket): drop both kinds, which leaves the surface closed and
  // manifold (checked for every shipped mesh). Any face that would still reuse a directed edge
  // is dropped too, so CGAL always gets an oriented edge-manifold mesh.
  std::vector<std::array<int, 3>> merged;
  std::map<std::array<int, 3>, int> copies;
  for (const auto& f : mesh_O_.faces) {
    const std::array<int, 3> g = {geodesic_of_vertex_[f[0]], geodesic_of_vertex_[f[1]],
                                  geodesic_of_vertex_[f[2]]};
    if (g[0] == g[1] || g[0] == g[2] || g[1] == g[2]) continue;
    merged.push_back(g);
    auto key = g;
    std::sort(key.begin(), key.end());
    ++copies[key];
  }
  std::set<std::pair<int, int>> used_halfedges;
  for (const auto& g : merged) {
    auto key = g;
    std::sort(key.begin(), key.end());
    if (copies[key] > 1) continue;
    const std::pair<int, int> halfedges[3] = {{g[0], g[1]}, {g[1], g[2]}, {g[2], g[0]}};
    if (used_halfedges.count(halfedges[0]) || used_halfedges.count(halfedges[1]) ||
        used_halfedges.count(halfedges[2])) {
      ++geodesic_faces_dropped_;
      continue;
    }
    used_halfedges.insert(halfedges, halfedges + 3);
    geodesic_mesh_.faces.push_back(g);
  }

  // Drop positions no face uses any more (every face on them collapsed): the heat method's
  // Laplacian would be singular there. Their mesh vertices keep geodesic id -1.
  std::vector<int> compact(geodesic_mesh_.vertices.size(), -1);
  for (const auto& f : geodesic_mesh_.faces) {
    for (int g : f) compact[g] = 0;
  }
  {
    TriangleMesh kept;
    std::vector<std::vector<int>> kept_vertices;
    for (std::size_t g = 0; g < compact.size(); ++g) {
      if (compact[g] < 0) continue;
      compact[g] = static_cast<int>(kept.vertices.size());
      kept.vertices.push_back(geodesic_mesh_.vertices[g]);
      kept_vertices.push_back(vertices_of_geodesic_[g]);
    }
    for (const auto& f : geodesic_mesh_.faces)
      kept.faces.push_back({compact[f[0]], compact[f[1]], compact[f[2]]});
    for (auto& g : geodesic_of_vertex_) g = compact[g];
    geodesic_mesh_ = std::move(kept);
    vertices_of_geodesic_ = std::move(kept_vertices);
  }

  // min-vertex() snaps to the cleaned surface's vertices (one per position), and G_min, the
  // accuracy of that snapping, is measured over the same vertices. On the gelatin box this
  // leaves out a vertex of a collapsed pocket 65 µm from its neighbour and gives 0.135 mm, the
  // paper's Table III value (0.013 cm); the other three Level III objects match either way.
  vertex_index_ = PointKdTree(geodesic_mesh_.vertices);
  g_min_m_ = std::numeric_limits<double>::infinity();
  for (int i = 0; i < static_cast<int>(geodesic_mesh_.vertices.size()); ++i) {
    const int j = vertex_index_.Nearest(geodesic_mesh_.vertices[i], i);
    if (j >= 0)
      g_min_m_ =
          std::min(g_min_m_, (geodesic_mesh_.vertices[i] - geodesic_mesh_.vertices[j]).norm());
  }

  const int n = static_cast<int>(geodesic_mesh_.vertices.size());
  faces_of_geodesic_vertex_.resize(n);
  UnionFind components(n);
  for (int f = 0; f < static_cast<int>(geodesic_mesh_.faces.size()); ++f) {
    const auto& face = geodesic_mesh_.faces[f];
    for (int k = 0; k < 3; ++k) {
      faces_of_geodesic_vertex_[face[k]].push_back(f);
      max_edge_m_ = std::max(
          max_edge_m_,
          (geodesic_mesh_.vertices[face[k]] - geodesic_mesh_.vertices[face[(k + 1) % 3]]).norm());
    }
    components.Join(face[0], face[1]);
    components.Join(face[0], face[2]);
  }
  std::map<int, int> component_id;
  component_of_.resize(n);
  for (int i = 0; i < n; ++i) {
    component_of_[i] =
        component_id.try_emplace(components.Find(i), static_cast<int>(component_id.size()))
            .first->second;
  }
  component_count_ = static_cast<int>(component_id.size());
  double edge_sum = 0.0;
  for (const auto& face : geodesic_mesh_.faces) {
    for (int k = 0; k < 3; ++k)
      edge_sum +=
          (geodesic_mesh_.vertices[face[k]] - geodesic_mesh_.vertices[face[(k + 1) % 3]]).norm();
  }
  const double mean_edge =
      geodesic_mesh_.faces.empty() ? 0.0 : edge_sum / (3.0 * geodesic_mesh_.faces.size());
  heat_slack_m_ = std::max(0.001, kHeatAbsoluteSlackEdges * mean_edge);
  heat_ = std::make_unique<internal::HeatGeodesics>(geodesic_mesh_);
}

ObjectModel::~ObjectModel() = default;

std::vector<Eigen::Vector3d> ObjectModel::IntersectionPoints(const TriangleMesh& other_O,
                                                             double tolerance_m) const {
  std::vector<Eigen::Vector3d> points;
  std::vector<int> candidates;
  for (const auto& f : other_O.faces) {
    const Triangle t{other_O.vertices[f[0]], other_O.vertices[f[1]], other_O.vertices[f[2]]};
    Eigen::AlignedBox3d box;
    box.extend(t.a).extend(t.b).extend(t.c);
    box.min().array() -= tolerance_m;
    box.max().array() += tolerance_m;
    candidates.clear();
    face_index_.Overlapping(box, &candidates);
    for (int g : candidates) {
      const auto& face = mesh_O_.faces[g];
      const Triangle u{mesh_O_.vertices[face[0]], mesh_O_.vertices[face[1]],
                       mesh_O_.vertices[face[2]]};
      TriangleContactPoints(t, u, tolerance_m, &points);
    }
  }
  return points;
}

std::vector<int> ObjectModel::GeodesicIds(const std::vector<int>& vertices) const {
  std::set<int> ids;
  for (int v : vertices) {
    if (geodesic_of_vertex_[v] >= 0) ids.insert(geodesic_of_vertex_[v]);
  }
  return {ids.begin(), ids.end()};
}

std::vector<double> ObjectModel::LocalExact(const std::vector<int>& sources,
                                            const std::vector<double>& to_sources_m,
                                            const std::vector<int>& queries,
                                            const Eigen::Vector3d& centre, double spread_m,
                                            double bound_m) const {
  std::vector<double> result(queries.size(), std::numeric_limits<double>::infinity());
  std::vector<int> pending(queries.size());
  std::iota(pending.begin(), pending.end(), 0);
  for (int pass = 0; pass < 2 && !pending.empty(); ++pass) {
    // Patch: the faces that can hold a point x with |x − q| + |x − V_c| <= bound (Euclidean
    // distances, both lower bounds of the geodesic ones). Every point of a geodesic from a query q
    // to the sources no longer than `bound` passes that test, so such an answer on the patch is
    // exact on the whole surface. Per face the test uses its corners, less twice its longest edge.
    std::vector<int> local_of;
    std::vector<char> core;
    const TriangleMesh patch = ExtractPatch(
        geodesic_mesh_, faces_of_geodesic_vertex_,
        [&](const std::array<int, 3>& face) {
          double lower = std::numeric_limits<double>::infinity(), longest = 0.0;
          for (int k = 0; k < 3; ++k) {
            const Eigen::Vector3d& v = geodesic_mesh_.vertices[face[k]];
            lower = std::min(lower, (v - centre).norm() + to_sources_m[face[k]]);
            longest = std::max(longest, (v - geodesic_mesh_.vertices[face[(k + 1) % 3]]).norm());
          }
          return lower - spread_m - 2.0 * longest <= bound_m;
        },
        &local_of, &core);
    std::vector<int> local_sources, local_queries, asked;
    for (int s : sources) {
      if (core[s]) local_sources.push_back(local_of[s]);
    }
    for (int k : pending) {
      if (!core[queries[k]]) continue;
      local_queries.push_back(local_of[queries[k]]);
      asked.push_back(k);
    }
    const bool whole_mesh = patch.faces.size() == geodesic_mesh_.faces.size();
    std::vector<double> d(asked.size(), std::numeric_limits<double>::infinity());
    if (!local_sources.empty() && !local_queries.empty()) {
      d = internal::ExactGeodesics(patch, local_sources, local_queries);
    }
    std::vector<int> still;
    double next_bound = 0.0;
    for (std::size_t j = 0; j < asked.size(); ++j) {
      if (d[j] <= bound_m || whole_mesh) {
        result[asked[j]] = d[j];
      } else {
        still.push_back(asked[j]);
        next_bound = std::max(next_bound, d[j]);
      }
    }
    pending = still;
    // A patch distance bounds the true one from above, so a patch of that bound certifies it;
    // with no path on the patch at all, fall back to the whole mesh.
    if (!std::isfinite(next_bound) || next_bound == 0.0) break;
    bound_m = next_bound;
  }
  if (!pending.empty()) {
    std::vector<int> rest;
    for (int k : pending) rest.push_back(queries[k]);
    const std::vector<double> d = internal::ExactGeodesics(geodesic_mesh_, sources, rest);
    for (std::size_t j = 0; j < pending.size(); ++j) result[pending[j]] = d[j];
  }
  return result;
}

std::vector<double> ObjectModel::LocalExactFromSource(int source, const std::vector<int>& queries,
                                                      double radius_m) const {
  // One pass: a query whose patch distance exceeds radius_m is farther than radius_m.
  const Eigen::Vector3d& centre = geodesic_mesh_.vertices[source];
  std::vector<int> local_of;
  std::vector<char> core;
  const TriangleMesh patch = ExtractPatch(
      geodesic_mesh_, faces_of_geodesic_vertex_,
      [&](const std::array<int, 3>& face) {
        const Eigen::Vector3d& a = geodesic_mesh_.vertices[face[0]];
        if ((a - centre).norm() > radius_m + max_edge_m_) return false;  // cheap reject
        const Eigen::Vector3d q = ClosestPointOnTriangle(
            centre, a, geodesic_mesh_.vertices[face[1]], geodesic_mesh_.vertices[face[2]]);
        return (q - centre).norm() <= radius_m;
      },
      &local_of, &core);
  std::vector<double> result(queries.size(), std::numeric_limits<double>::infinity());
  std::vector<int> local_queries, asked;
  for (std::size_t k = 0; k < queries.size(); ++k) {
    if (core[queries[k]]) {
      local_queries.push_back(local_of[queries[k]]);
      asked.push_back(static_cast<int>(k));
    }
  }
  if (!core[source] || local_queries.empty()) return result;
  const std::vector<double> d = internal::ExactGeodesics(patch, {local_of[source]}, local_queries);
  for (std::size_t j = 0; j < asked.size(); ++j) result[asked[j]] = d[j];
  return result;
}

SourceField ObjectModel::PrepareSources(const std::vector<int>& vertices) {
  SourceField field;
  field.sources = GeodesicIds(vertices);
  std::set<int> components;
  for (int s : field.sources) components.insert(component_of_[s]);
  field.source_components.assign(components.begin(), components.end());
  if (field.sources.empty()) return field;
  field.heat_m = heat_->DistancesFrom(field.sources);
  std::vector<Eigen::Vector3d> points;
  for (int s : field.sources) points.push_back(geodesic_mesh_.vertices[s]);
  const PointKdTree index(points);
  field.euclidean_m.resize(geodesic_mesh_.vertices.size());
  for (std::size_t v = 0; v < field.euclidean_m.size(); ++v) {
    field.euclidean_m[v] =
        (points[index.Nearest(geodesic_mesh_.vertices[v])] - geodesic_mesh_.vertices[v]).norm();
  }
  return field;
}

GeodesicResult ObjectModel::MaxMinGeodesic(const std::vector<int>& sources,
                                           const std::vector<int>& queries, GeodesicMethod method) {
  return MaxMinGeodesic(PrepareSources(sources), queries, method);
}

GeodesicResult ObjectModel::MaxMinGeodesic(const SourceField& field,
                                           const std::vector<int>& queries,
                                           GeodesicMethod method) const {
  GeodesicResult result;
  const std::vector<int> g_queries = GeodesicIds(queries);
  if (field.sources.empty() || g_queries.empty()) {
    result.reason =
        field.sources.empty() ? "no desired-region vertex" : "no reached contact vertex";
    return result;
  }
  for (int q : g_queries) {
    if (!std::binary_search(field.source_components.begin(), field.source_components.end(),
                            component_of_[q])) {
      result.reason =
          "unreachable: reached contact vertex " + std::to_string(vertices_of_geodesic_[q][0]) +
          " lies on a part of the object mesh (one of " + std::to_string(component_count_) +
          " connected components) that holds no desired-region vertex";
      return result;
    }
  }

  std::vector<double> distances;
  if (method == GeodesicMethod::kExact) {
    distances = internal::ExactGeodesics(geodesic_mesh_, field.sources, g_queries);
  } else {
    const std::vector<double>& heat = field.heat_m;
    double largest = 0.0;
    bool heat_failed = false;
    for (int q : g_queries) {
      heat_failed |= !std::isfinite(heat[q]);
      if (std::isfinite(heat[q])) largest = std::max(largest, heat[q]);
    }
    if (heat_failed && method == GeodesicMethod::kHeatUnrefined) {
      result.reason = "the heat method returned a non-finite distance";
      return result;
    }
    if (heat_failed) {
      // A mesh the heat method cannot handle (e.g. degenerate triangles): answer exactly instead.
      return MaxMinGeodesic(field, queries, GeodesicMethod::kExact);
    }
    if (method == GeodesicMethod::kHeatUnrefined) {
      result.value_m = largest;
      return result;
    }
    // Only reached vertices whose estimate is near the largest can hold the maximum. Take them
    // from the largest estimate down, in groups a centimetre across, and get their exact
    // distances on a certified local patch; stop once no remaining estimate could beat the
    // exact maximum.
    std::vector<int> candidates;
    for (int q : g_queries) {
      if (heat[q] >= largest * (1.0 - kHeatRelativeSlack) - heat_slack_m_) candidates.push_back(q);
    }
    std::sort(candidates.begin(), candidates.end(),
              [&](int a, int b) { return heat[a] > heat[b]; });
    double exact_max = 0.0;
    std::vector<char> done(candidates.size(), 0);
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (done[i]) continue;
      const double estimate = heat[candidates[i]];
      if (estimate * (1.0 + kHeatRelativeSlack) + heat_slack_m_ < exact_max) break;
      const Eigen::Vector3d first = geodesic_mesh_.vertices[candidates[i]];
      std::vector<int> group;
      Eigen::AlignedBox3d extent;
      for (std::size_t j = i; j < candidates.size(); ++j) {
        const Eigen::Vector3d& p = geodesic_mesh_.vertices[candidates[j]];
        if (!done[j] && (p - first).norm() <= kGroupSpread_m) {
          group.push_back(candidates[j]);
          extent.extend(p);
          done[j] = 1;
        }
      }
      // A bound just above the estimate; LocalExact redoes the rare underestimate.
      const std::vector<double> d = LocalExact(field.sources, field.euclidean_m, group,
                                               extent.center(), 0.5 * extent.diagonal().norm(),
                                               estimate * (1.0 + kPatchMargin) + heat_slack_m_);
      for (double x : d) {
        distances.push_back(x);
        exact_max = std::max(exact_max, x);
      }
    }
  }
  result.value_m = *std::max_element(distances.begin(), distances.end());
  if (!std::isfinite(*result.value_m)) {
    result.value_m.reset();
    result.reason = "unreachable on the mesh surface";
  }
  return result;
}

std::vector<int> ObjectModel::GeodesicDisc(const Eigen::Vector3d& center_O, double radius_m) const {
  const int center = geodesic_of_vertex_[NearestVertex(center_O)];
  if (center < 0) return {};
  const int n = static_cast<int>(geodesic_mesh_.vertices.size());
  std::vector<int> near;
  for (int i = 0; i < n; ++i) {
    if ((geodesic_mesh_.vertices[i] - geodesic_mesh_.vertices[center]).norm() <= radius_m)
      near.push_back(i);
  }
  // Exact distance from the centre to each vertex within the Euclidean ball (no vertex outside
  // it can be geodesically closer than radius_m).
  std::vector<int> disc;
  std::vector<double> d(near.size(), std::numeric_limits<double>::infinity());
  if (!near.empty()) {
    // Sources and queries swap roles: distances from the centre, certified on its ball.
    const std::vector<double> from_centre = LocalExactFromSource(center, near, radius_m);
    d = from_centre;
  }
  for (std::size_t k = 0; k < near.size(); ++k) {
    if (d[k] <= radius_m) {
      for (int v : vertices_of_geodesic_[near[k]]) disc.push_back(v);
    }
  }
  std::sort(disc.begin(), disc.end());
  return disc;
}

}  // namespace ihm::scoring
