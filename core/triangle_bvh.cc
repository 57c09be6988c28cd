#include "core/triangle_bvh.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace ihm {

std::optional<double> RayCrossesFace(const TriangleMesh& mesh, int f, const Eigen::Vector3d& origin,
                                     const Eigen::Vector3d& direction) {
  const auto& face = mesh.faces[f];
  const Eigen::Vector3d& a = mesh.vertices[face[0]];
  const Eigen::Vector3d e1 = mesh.vertices[face[1]] - a, e2 = mesh.vertices[face[2]] - a;
  const Eigen::Vector3d p = direction.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-15) return std::nullopt;
  const Eigen::Vector3d s = origin - a;
  const double u = s.dot(p) / det;
  if (u < 0.0 || u > 1.0) return std::nullopt;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = direction.dot(q) / det;
  if (v < 0.0 || u + v > 1.0) return std::nullopt;
  const double t = e2.dot(q) / det;
  if (t <= 1e-7) return std::nullopt;
  return t;
}

namespace {

// Keeps the nearer hit, the lower face index on a tie (the order of a scan over all faces).
void Keep(std::optional<RayHit>* best, double t, int face) {
  if (!*best || t < (*best)->t || (t == (*best)->t && face < (*best)->face))
    *best = RayHit{t, face};
}

// The ray parameter where it enters `box`, or none when it misses it or enters beyond `t_max`.
bool RayMeetsBox(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& origin,
                 const Eigen::Vector3d& inverse_dir, double t_max) {
  double t0 = 0.0, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    double a = (box.min()[k] - origin[k]) * inverse_dir[k];
    double b = (box.max()[k] - origin[k]) * inverse_dir[k];
    if (std::isnan(a) || std::isnan(b)) {  // parallel to this slab and on its plane: inside
      a = -INFINITY;
      b = INFINITY;
    }
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

std::optional<RayHit> FirstRayHit(const TriangleMesh& mesh, const Eigen::Vector3d& origin,
                                  const Eigen::Vector3d& direction) {
  std::optional<RayHit> best;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    if (const auto t = RayCrossesFace(mesh, f, origin, direction)) Keep(&best, *t, f);
  }
  return best;
}

TriangleBvh::TriangleBvh(const TriangleMesh& mesh) {
  const int n = static_cast<int>(mesh.faces.size());
  face_boxes_.resize(n);
  centroids_.resize(n);
  for (int f = 0; f < n; ++f) {
    Eigen::AlignedBox3d box;
    for (int k = 0; k < 3; ++k) box.extend(mesh.vertices[mesh.faces[f][k]]);
    face_boxes_[f] = box;
    centroids_[f] = box.center();
  }
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0);
  nodes_.reserve(2 * n / 4 + 2);
  root_ = Build(0, n);
}

int TriangleBvh::Build(int begin, int end) {
  if (begin >= end) return -1;
  Node node;
  Eigen::AlignedBox3d centre_box;
  for (int i = begin; i < end; ++i) {
    node.box.extend(face_boxes_[order_[i]]);
    centre_box.extend(centroids_[order_[i]]);
  }
  constexpr int kLeafSize = 4;
  const int index = static_cast<int>(nodes_.size());
  if (end - begin <= kLeafSize) {
    node.first = begin;
    node.count = end - begin;
    nodes_.push_back(node);
    return index;
  }
  int axis = 0;
  centre_box.sizes().maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int a, int b) { return centroids_[a][axis] < centroids_[b][axis]; });
  nodes_.push_back(node);
  const int left = Build(begin, mid);
  const int right = Build(mid, end);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

void TriangleBvh::Overlapping(const Eigen::AlignedBox3d& box, std::vector<int>* faces) const {
  if (root_ < 0) return;
  std::vector<int> stack = {root_};
  while (!stack.empty()) {
    const Node& n = nodes_[stack.back()];
    stack.pop_back();
    if (!n.box.intersects(box)) continue;
    if (n.count > 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        if (face_boxes_[order_[i]].intersects(box)) faces->push_back(order_[i]);
      }
      continue;
    }
    if (n.left >= 0) stack.push_back(n.left);
    if (n.right >= 0) stack.push_back(n.right);
  }
}

std::optional<RayHit> TriangleBvh::FirstHit(const TriangleMesh& mesh, const Eigen::Vector3d& origin,
                                            const Eigen::Vector3d& direction) const {
  std::optional<RayHit> best;
  if (root_ < 0) return best;
  const Eigen::Vector3d inverse_dir = direction.cwiseInverse();
  int stack[64];
  int top = 0;
  stack[top++] = root_;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    // A box entered only beyond the best hit so far cannot hold a nearer one (ties are kept).
    if (!RayMeetsBox(n.box, origin, inverse_dir, best ? best->t : INFINITY)) continue;
    if (n.count > 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const int f = order_[i];
        if (const auto t = RayCrossesFace(mesh, f, origin, direction)) Keep(&best, *t, f);
      }
      continue;
    }
    if (n.left >= 0) stack[top++] = n.left;
    if (n.right >= 0) stack[top++] = n.right;
  }
  return best;
}

std::optional<SurfacePoint> TriangleBvh::Closest(const TriangleMesh& mesh, const Eigen::Vector3d& p,
                                                 double max_distance) const {
  std::optional<SurfacePoint> best;
  if (root_ < 0) return best;
  double best_sq = max_distance * max_distance;
  int stack[64];
  int top = 0;
  stack[top++] = root_;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (n.box.squaredExteriorDistance(p) > best_sq) continue;
    if (n.count > 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const int f = order_[i];
        if (face_boxes_[f].squaredExteriorDistance(p) > best_sq) continue;
        const auto& face = mesh.faces[f];
        const Eigen::Vector3d q = ClosestPointOnTriangle(
            p, mesh.vertices[face[0]], mesh.vertices[face[1]], mesh.vertices[face[2]]);
        const double d_sq = (q - p).squaredNorm();
        if (d_sq <= best_sq && (!best || d_sq < best_sq || f < best->face)) {
          best_sq = d_sq;
          best = SurfacePoint{q, f, 0.0};
        }
      }
      continue;
    }
    // The nearer child first, so the bound tightens sooner.
    const int near = n.left, far = n.right;
    const bool swap =
        near >= 0 && far >= 0 &&
        nodes_[near].box.squaredExteriorDistance(p) < nodes_[far].box.squaredExteriorDistance(p);
    if (swap) {
      stack[top++] = far;
      stack[top++] = near;
    } else {
      if (near >= 0) stack[top++] = near;
      if (far >= 0) stack[top++] = far;
    }
  }
  if (best) best->distance = std::sqrt(best_sq);
  return best;
}

}  // namespace ihm
