#include "scoring/surface_distance.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/mesh_query.h"
#include "scoring/spatial_index.h"

namespace ihm::scoring {
namespace {

// Where two hulls of a decomposition meet inside the object, their cut faces may stand apart by
// up to the hull thinning tolerance (0.5 mm, sim/convex_decomposition.h): a crack no body can
// enter, so hull surface that close to another hull is a seam, not surface.
constexpr double kSeam_m = 0.0006;

struct Samples {
  std::vector<Eigen::Vector3d> points;
  std::vector<int> faces;  // the face of `mesh` each point lies on
  const TriangleMesh* mesh = nullptr;
};

void SampleInto(const TriangleMesh& mesh, int count, std::mt19937_64& rng, Samples* out) {
  for (const SurfaceSample& s : SampleSurface(mesh, count, rng)) {
    out->points.push_back(s.point);
    out->faces.push_back(s.face);
  }
}

// Inside a closed convex mesh: behind every face plane by more than `depth` (a negative depth
// counts points up to that far outside as inside, e.g. on a face shared with a neighbour).
bool InsideConvex(const TriangleMesh& hull, const Eigen::Vector3d& p, double depth) {
  for (int f = 0; f < static_cast<int>(hull.faces.size()); ++f) {
    const Eigen::Vector3d n = FaceNormal(hull, f);
    if (n.squaredNorm() < 0.5) continue;
    if (n.dot(p - hull.vertices[hull.faces[f][0]]) > -depth) return false;
  }
  return true;
}

double TriangleDistance(const TriangleMesh& mesh, int f, const Eigen::Vector3d& p) {
  const auto& face = mesh.faces[f];
  return (p - ClosestPointOnTriangle(p, mesh.vertices[face[0]], mesh.vertices[face[1]],
                                     mesh.vertices[face[2]]))
      .norm();
}

// Exact distance of each point to the nearest face of `target`'s meshes: the nearest target
// sample's face gives an upper bound d, and only faces within the box of half-size d can beat it.
std::vector<double> Distances(const std::vector<Eigen::Vector3d>& points,
                              const std::vector<Samples>& target) {
  std::vector<Eigen::Vector3d> all;
  std::vector<std::pair<int, int>> owner;  // (sample set, index)
  std::vector<TriangleBvh> bvhs;
  for (int s = 0; s < static_cast<int>(target.size()); ++s) {
    bvhs.emplace_back(*target[s].mesh);
    for (int i = 0; i < static_cast<int>(target[s].points.size()); ++i) {
      all.push_back(target[s].points[i]);
      owner.emplace_back(s, i);
    }
  }
  const PointKdTree tree(all);
  std::vector<double> out;
  out.reserve(points.size());
  std::vector<int> faces;
  for (const auto& p : points) {
    const int k = tree.Nearest(p);
    if (k < 0) return {};
    const auto [s0, i0] = owner[k];
    double best = TriangleDistance(*target[s0].mesh, target[s0].faces[i0], p);
    const Eigen::AlignedBox3d box(p - Eigen::Vector3d::Constant(best),
                                  p + Eigen::Vector3d::Constant(best));
    for (std::size_t s = 0; s < target.size(); ++s) {
      faces.clear();
      bvhs[s].Overlapping(box, &faces);
      for (int f : faces) best = std::min(best, TriangleDistance(*target[s].mesh, f, p));
    }
    out.push_back(best);
  }
  return out;
}

}  // namespace

SurfaceDistance VisualToHullsDistance(const TriangleMesh& visual,
                                      const std::vector<TriangleMesh>& hulls, int samples,
                                      std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Samples visual_samples;
  visual_samples.mesh = &visual;
  SampleInto(visual, samples, rng, &visual_samples);

  // Hull samples in proportion to each hull's area; those inside another hull, or within the
  // seam width of it (two pieces' cut faces), are interior.
  double hull_area = 0.0;
  for (const auto& h : hulls) hull_area += SurfaceArea(h);
  std::vector<Samples> hull_samples(hulls.size());
  std::vector<Eigen::Vector3d> union_points;
  for (std::size_t k = 0; k < hulls.size(); ++k) {
    Samples raw;
    raw.mesh = &hulls[k];
    SampleInto(
        hulls[k],
        static_cast<int>(std::ceil(samples * SurfaceArea(hulls[k]) / std::max(hull_area, 1e-12))),
        rng, &raw);
    hull_samples[k].mesh = &hulls[k];
    for (std::size_t i = 0; i < raw.points.size(); ++i) {
      bool interior = false;
      for (std::size_t j = 0; j < hulls.size() && !interior; ++j)
        interior = j != k && InsideConvex(hulls[j], raw.points[i], -kSeam_m);
      if (interior) continue;
      hull_samples[k].points.push_back(raw.points[i]);
      hull_samples[k].faces.push_back(raw.faces[i]);
      union_points.push_back(raw.points[i]);
    }
  }

  SurfaceDistance result;
  const std::vector<double> to_collision = Distances(visual_samples.points, hull_samples);
  const std::vector<double> to_visual = Distances(union_points, {visual_samples});
  double sum = 0.0;
  for (double d : to_collision)
    result.visual_to_collision_max_m = std::max(result.visual_to_collision_max_m, d), sum += d;
  for (double d : to_visual)
    result.collision_to_visual_max_m = std::max(result.collision_to_visual_max_m, d), sum += d;
  const std::size_t n = to_collision.size() + to_visual.size();
  result.mean_m = n ? sum / static_cast<double>(n) : 0.0;
  result.sample_spacing_m = std::sqrt(SurfaceArea(visual) / std::max(samples, 1));
  return result;
}

}  // namespace ihm::scoring
