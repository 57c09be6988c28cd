#include "sim/convex_decomposition.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <random>

#include <LinearMath/btConvexHullComputer.h>

#include "core/mesh_query.h"

namespace ihm::sim {
namespace {

using Vec = Eigen::Vector3d;

// The convex hull of `points` as a closed, outward-wound triangle mesh (empty when degenerate).
TriangleMesh Hull(const std::vector<Vec>& points) {
  TriangleMesh mesh;
  if (points.size() < 4) return mesh;
  std::vector<double> coords;
  coords.reserve(points.size() * 3);
  for (const Vec& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  btConvexHullComputer computer;
  computer.compute(coords.data(), static_cast<int>(3 * sizeof(double)),
                   static_cast<int>(points.size()), 0, 0);
  for (int i = 0; i < computer.vertices.size(); ++i) {
    const btVector3& v = computer.vertices[i];
    mesh.vertices.emplace_back(v.x(), v.y(), v.z());
  }
  for (int f = 0; f < computer.faces.size(); ++f) {
    const btConvexHullComputer::Edge* first = &computer.edges[computer.faces[f]];
    std::vector<int> polygon = {first->getSourceVertex()};
    for (const auto* e = first->getNextEdgeOfFace(); e != first; e = e->getNextEdgeOfFace())
      polygon.push_back(e->getSourceVertex());
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
      mesh.faces.push_back({polygon[0], polygon[k], polygon[k + 1]});
  }
  if (mesh.faces.empty() || std::abs(EnclosedVolume(mesh)) < 1e-15) return {};
  if (EnclosedVolume(mesh) < 0) {
    for (auto& face : mesh.faces) std::swap(face[1], face[2]);
  }
  return mesh;
}

// How far p lies outside a convex mesh (≤ 0 inside): the largest signed distance to a face plane.
double OutsideDistance(const TriangleMesh& hull, const std::vector<Vec>& normals, const Vec& p) {
  double worst = -1e9;
  for (std::size_t f = 0; f < hull.faces.size(); ++f)
    worst = std::max(worst, normals[f].dot(p - hull.vertices[hull.faces[f][0]]));
  return worst;
}

std::vector<Vec> FaceNormals(const TriangleMesh& mesh) {
  std::vector<Vec> normals;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f)
    normals.push_back(FaceNormal(mesh, f));
  return normals;
}

// A hull of at most max_vertices of the points' hull vertices, grown greedily from the extremes
// along 13 directions by the vertex furthest outside, until none is further than simplify_m. The
// outside distance is convex, so the full hull's vertices bound every point's.
// *residual_m is how far the furthest point stays outside it (more than simplify_m only when the
// vertex cap stopped the growth).
TriangleMesh SimplifiedHull(const std::vector<Vec>& points, const DecompositionOptions& options,
                            double* residual_m) {
  *residual_m = 0.0;
  const TriangleMesh full = Hull(points);
  if (full.empty() || static_cast<int>(full.vertices.size()) <= 8) return full;
  const std::vector<Vec>& candidates = full.vertices;
  std::vector<char> chosen(candidates.size(), 0);
  const std::array<Vec, 13> directions = {Vec(1, 0, 0),  Vec(0, 1, 0), Vec(0, 0, 1),  Vec(1, 1, 0),
                                          Vec(1, -1, 0), Vec(1, 0, 1), Vec(1, 0, -1), Vec(0, 1, 1),
                                          Vec(0, 1, -1), Vec(1, 1, 1), Vec(1, 1, -1), Vec(1, -1, 1),
                                          Vec(-1, 1, 1)};
  for (const Vec& d : directions) {
    for (double sign : {1.0, -1.0}) {
      std::size_t best = 0;
      for (std::size_t i = 1; i < candidates.size(); ++i) {
        if (sign * candidates[i].dot(d) > sign * candidates[best].dot(d)) best = i;
      }
      chosen[best] = 1;
    }
  }
  TriangleMesh hull;
  for (;;) {
    std::vector<Vec> picked;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (chosen[i]) picked.push_back(candidates[i]);
    }
    hull = Hull(picked);
    if (hull.empty()) return full;
    const std::vector<Vec> normals = FaceNormals(hull);
    std::size_t worst = 0;
    double worst_distance = -1e9;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (chosen[i]) continue;
      const double d = OutsideDistance(hull, normals, candidates[i]);
      if (d > worst_distance) worst_distance = d, worst = i;
    }
    *residual_m = std::max(0.0, worst_distance);
    if (worst_distance < options.simplify_m ||
        static_cast<int>(picked.size()) >= options.max_hull_vertices)
      return hull;
    chosen[worst] = 1;
  }
}

// The object's surface with per-face boxes and normals, for the hull-error estimate, and the
// angle-weighted pseudo-normals of its vertices and edges: the sign of (q - c)·n at q's closest
// point c, with n the normal of the feature c lies on, says outside or inside exactly on a closed
// mesh (Bærentzen and Aanæs 2005), where a face normal alone is wrong beside sharp edges.
struct Surface {
  const TriangleMesh* mesh = nullptr;
  std::vector<Eigen::AlignedBox3d> boxes;
  std::vector<Vec> normals;
  std::vector<Vec> vertex_normals;
  std::vector<std::array<Vec, 3>> edge_normals;  // per face, of its edge from corner k to k + 1
};

Surface MakeSurface(const TriangleMesh& mesh) {
  Surface surface;
  surface.mesh = &mesh;
  surface.normals = FaceNormals(mesh);
  surface.vertex_normals.assign(mesh.vertices.size(), Vec::Zero());
  std::map<std::pair<int, int>, Vec> edge_sums;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const auto& face = mesh.faces[f];
    Eigen::AlignedBox3d box;
    for (int k = 0; k < 3; ++k) {
      box.extend(mesh.vertices[face[k]]);
      const Vec e1 = (mesh.vertices[face[(k + 1) % 3]] - mesh.vertices[face[k]]).normalized();
      const Vec e2 = (mesh.vertices[face[(k + 2) % 3]] - mesh.vertices[face[k]]).normalized();
      surface.vertex_normals[face[k]] +=
          std::acos(std::clamp(e1.dot(e2), -1.0, 1.0)) * surface.normals[f];
      const auto key = std::minmax(face[k], face[(k + 1) % 3]);
      edge_sums.try_emplace(key, Vec::Zero()).first->second += surface.normals[f];
    }
    surface.boxes.push_back(box);
  }
  for (const auto& face : mesh.faces) {
    std::array<Vec, 3> normals;
    for (int k = 0; k < 3; ++k) normals[k] = edge_sums.at(std::minmax(face[k], face[(k + 1) % 3]));
    surface.edge_normals.push_back(normals);
  }
  return surface;
}

// The pseudo-normal at c, the closest point to some q on face f: the face's, an edge's or a
// vertex's, by where c lies in the triangle.
Vec PseudoNormalAt(const Surface& surface, int f, const Vec& c) {
  const auto& face = surface.mesh->faces[f];
  const Vec& a = surface.mesh->vertices[face[0]];
  const Vec ab = surface.mesh->vertices[face[1]] - a, ac = surface.mesh->vertices[face[2]] - a,
            ap = c - a;
  const double d00 = ab.dot(ab), d01 = ab.dot(ac), d11 = ac.dot(ac), d20 = ap.dot(ab),
               d21 = ap.dot(ac);
  const double denom = d00 * d11 - d01 * d01;
  if (denom <= 0.0) return surface.normals[f];
  const double v = (d11 * d20 - d01 * d21) / denom, w = (d00 * d21 - d01 * d20) / denom;
  const std::array<double, 3> weight = {1.0 - v - w, v, w};  // of corners 0, 1, 2
  constexpr double kOnBoundary = 1e-6;
  const std::array<bool, 3> zero = {weight[0] < kOnBoundary, weight[1] < kOnBoundary,
                                    weight[2] < kOnBoundary};
  for (int k = 0; k < 3; ++k) {
    if (zero[(k + 1) % 3] && zero[(k + 2) % 3]) return surface.vertex_normals[face[k]];
  }
  for (int k = 0; k < 3; ++k) {
    if (zero[(k + 2) % 3]) return surface.edge_normals[f][k];  // on the edge from corner k to k + 1
  }
  return surface.normals[f];
}

// Where a hull is furthest from the solid, and how far: a point of the hull or of the surface.
struct ErrorSpot {
  double depth_m = 0.0;
  Vec at = Vec::Zero();
};

// The deepest concavity a hull bridges, seen from the hull: over samples of its faces outside the
// solid (by the pseudo-normal at the closest surface point), the largest distance to the surface,
// at that surface point.
ErrorSpot HullError(const TriangleMesh& hull, const Surface& surface, std::mt19937_64& rng) {
  const TriangleMesh& mesh = *surface.mesh;
  Eigen::AlignedBox3d region = BoundingBox(hull);
  region.extend(region.min() - Vec::Constant(0.01)).extend(region.max() + Vec::Constant(0.01));
  std::vector<int> nearby;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    if (region.intersects(surface.boxes[f])) nearby.push_back(f);
  }
  std::vector<Vec> samples = hull.vertices;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double area = SurfaceArea(hull);
  for (int f = 0; f < static_cast<int>(hull.faces.size()); ++f) {
    const int count = 1 + static_cast<int>(300.0 * FaceArea(hull, f) / std::max(area, 1e-12));
    const auto& face = hull.faces[f];
    for (int k = 0; k < count; ++k) {
      double u = uniform(rng), v = uniform(rng);
      if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
      const Vec& a = hull.vertices[face[0]];
      samples.push_back(a + u * (hull.vertices[face[1]] - a) + v * (hull.vertices[face[2]] - a));
    }
  }
  ErrorSpot worst;
  for (const Vec& q : samples) {
    double best = 1e9;
    int best_face = -1;
    Vec best_point = Vec::Zero();
    for (int f : nearby) {
      if (surface.boxes[f].exteriorDistance(q) >= best) continue;
      const auto& face = mesh.faces[f];
      const Vec c = ClosestPointOnTriangle(q, mesh.vertices[face[0]], mesh.vertices[face[1]],
                                           mesh.vertices[face[2]]);
      const double d = (q - c).norm();
      if (d < best) best = d, best_face = f, best_point = c;
    }
    if (best_face >= 0 && best > worst.depth_m &&
        PseudoNormalAt(surface, best_face, best_point).dot(q - best_point) > 0.0) {
      worst = {best, best_point};
    }
  }
  return worst;
}

// Points of the solid's cross-section by the plane x[axis] = value inside `box`: a grid of about
// `spacing` kept where an even-odd test against the section's segments says inside, and the
// segments' ends.
std::vector<Vec> CutPoints(const TriangleMesh& mesh, int axis, double value,
                           const Eigen::AlignedBox3d& box, double spacing) {
  const int u_axis = (axis + 1) % 3, w_axis = (axis + 2) % 3;
  std::vector<std::array<Eigen::Vector2d, 2>> segments;
  std::vector<Vec> out;
  for (const auto& face : mesh.faces) {
    std::array<Vec, 3> p = {mesh.vertices[face[0]], mesh.vertices[face[1]], mesh.vertices[face[2]]};
    std::vector<Vec> crossing;
    for (int k = 0; k < 3; ++k) {
      const Vec& a = p[k];
      const Vec& b = p[(k + 1) % 3];
      const bool a_above = a[axis] >= value, b_above = b[axis] >= value;
      if (a_above == b_above) continue;
      crossing.push_back(a + (b - a) * ((value - a[axis]) / (b[axis] - a[axis])));
    }
    if (crossing.size() != 2) continue;
    segments.push_back({Eigen::Vector2d(crossing[0][u_axis], crossing[0][w_axis]),
                        Eigen::Vector2d(crossing[1][u_axis], crossing[1][w_axis])});
    for (const Vec& c : crossing) {
      if (box.contains(c)) out.push_back(c);
    }
  }
  // The grid runs edge to edge, so the pieces on either side of a later cut keep points on this
  // cut's edges and their hulls meet without a gap.
  const auto steps = [&](int a) {
    return std::max(1, static_cast<int>(std::ceil(box.sizes()[a] / spacing)));
  };
  const int nu = steps(u_axis), nw = steps(w_axis);
  for (int i = 0; i <= nu; ++i) {
    const double u = box.min()[u_axis] + box.sizes()[u_axis] * i / nu;
    for (int j = 0; j <= nw; ++j) {
      const double w = box.min()[w_axis] + box.sizes()[w_axis] * j / nw;
      bool inside = false;
      for (const auto& s : segments) {
        if ((s[0].y() > w) == (s[1].y() > w)) continue;
        const double u_cross =
            s[0].x() + (w - s[0].y()) * (s[1].x() - s[0].x()) / (s[1].y() - s[0].y());
        if (u_cross > u) inside = !inside;
      }
      if (!inside) continue;
      Vec p;
      p[axis] = value;
      p[u_axis] = u;
      p[w_axis] = w;
      out.push_back(p);
    }
  }
  return out;
}

// ... and seen from the surface: the deepest of the piece's surface vertices under its hull (a
// narrow slot the hull's faces pass close to but over).
ErrorSpot BuriedDepth(const TriangleMesh& hull, const std::vector<Vec>& surface_points) {
  const std::vector<Vec> normals = FaceNormals(hull);
  ErrorSpot deepest;
  for (const Vec& p : surface_points) {
    const double depth = -OutsideDistance(hull, normals, p);
    if (depth > deepest.depth_m) deepest = {depth, p};
  }
  return deepest;
}

struct Piece {
  Eigen::AlignedBox3d box;
  std::vector<Vec> points;   // surface vertices and cut points of the solid inside box
  std::vector<Vec> surface;  // the surface vertices alone
  DecompositionPiece result;
  Vec worst_at = Vec::Zero();  // the surface point where result.error_m was found
  bool splittable = true;
};

}  // namespace

std::vector<DecompositionPiece> DecomposeConvex(const TriangleMesh& mesh,
                                                const DecompositionOptions& options) {
  const Surface surface = MakeSurface(mesh);
  std::mt19937_64 rng(1);
  auto evaluate = [&](Piece& piece) {
    double residual = 0.0;
    piece.result.hull = SimplifiedHull(piece.points, options, &residual);
    piece.result.error_m = 0.0;
    if (piece.result.hull.empty()) return;
    const ErrorSpot bridged = HullError(piece.result.hull, surface, rng);
    const ErrorSpot buried = BuriedDepth(piece.result.hull, piece.surface);
    const ErrorSpot& worst = bridged.depth_m >= buried.depth_m ? bridged : buried;
    piece.result.error_m = std::max(residual, worst.depth_m);
    piece.worst_at = worst.at;
  };

  std::vector<Piece> pieces(1);
  pieces[0].box = BoundingBox(mesh);
  pieces[0].points = pieces[0].surface = mesh.vertices;
  evaluate(pieces[0]);
  // Each round splits a piece or marks it whole; rounds that drop an empty part do not add one.
  for (int round = 0;
       static_cast<int>(pieces.size()) < options.max_pieces && round < 4 * options.max_pieces;
       ++round) {
    int worst = -1;
    for (int i = 0; i < static_cast<int>(pieces.size()); ++i) {
      if (pieces[i].splittable && pieces[i].result.error_m > options.tolerance_m &&
          (worst < 0 || pieces[i].result.error_m > pieces[worst].result.error_m)) {
        worst = i;
      }
    }
    if (worst < 0) break;
    // Across one of the three axes at a quarter, half or three quarters of what the piece holds,
    // or through the surface point of its worst error (a cut there parts a concave corner's two
    // sides): whichever leaves the smaller worst error in its parts (ties: the middle, the longer
    // side).
    Eigen::AlignedBox3d extent;
    for (const Vec& p : pieces[worst].points) extent.extend(p);
    std::optional<std::pair<Piece, Piece>> best;
    double best_error = 1e9;
    for (int candidate = 0; candidate < 12; ++candidate) {
      const int axis = candidate % 3;
      if (extent.sizes()[axis] < 2 * options.cut_spacing_m) continue;
      const double value =
          candidate >= 9 ? pieces[worst].worst_at[axis]
                         : extent.min()[axis] +
                               extent.sizes()[axis] * (0.25 + 0.25 * (candidate / 3 == 0   ? 1
                                                                      : candidate / 3 == 1 ? 0
                                                                                           : 2));
      if (value < extent.min()[axis] + options.cut_spacing_m ||
          value > extent.max()[axis] - options.cut_spacing_m)
        continue;
      Piece low, high;
      low.box = high.box = pieces[worst].box;
      low.box.max()[axis] = value;
      high.box.min()[axis] = value;
      for (const Vec& p : pieces[worst].points) {
        if (p[axis] <= value) low.points.push_back(p);
        if (p[axis] >= value) high.points.push_back(p);
      }
      for (const Vec& p : pieces[worst].surface)
        (p[axis] <= value ? low : high).surface.push_back(p);
      const std::vector<Vec> cut =
          CutPoints(mesh, axis, value, pieces[worst].box, options.cut_spacing_m);
      low.points.insert(low.points.end(), cut.begin(), cut.end());
      high.points.insert(high.points.end(), cut.begin(), cut.end());
      evaluate(low);
      evaluate(high);
      // A part with no volume holds only points on the piece's faces, which the pieces beside it
      // cover: it is dropped. (A sliver split into such parts bridged empty space.) Dropping one
      // must lower the error, or the same piece would come back forever.
      if ((low.result.hull.empty() || high.result.hull.empty()) &&
          std::max(low.result.error_m, high.result.error_m) >= pieces[worst].result.error_m) {
        continue;
      }
      const double error =
          std::max(low.result.error_m, high.result.error_m) - 1e-6 * extent.sizes()[axis];
      if (error < best_error) {
        best_error = error;
        best.emplace(std::move(low), std::move(high));
      }
    }
    if (!best) {
      pieces[worst].splittable = false;  // a sliver: keep the piece whole
      continue;
    }
    Piece low = std::move(best->first), high = std::move(best->second);
    pieces.erase(pieces.begin() + worst);
    if (!low.result.hull.empty()) pieces.insert(pieces.begin() + worst, std::move(low));
    if (!high.result.hull.empty()) pieces.push_back(std::move(high));
  }
  std::vector<DecompositionPiece> out;
  for (auto& piece : pieces) {
    if (!piece.result.hull.empty()) out.push_back(std::move(piece.result));
  }
  return out;
}

}  // namespace ihm::sim
