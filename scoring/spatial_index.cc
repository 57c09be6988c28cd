#include "scoring/spatial_index.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace ihm::scoring {

PointKdTree::PointKdTree(std::vector<Eigen::Vector3d> points) : points_(std::move(points)) {
  std::vector<int> ids(points_.size());
  std::iota(ids.begin(), ids.end(), 0);
  nodes_.reserve(points_.size());
  root_ = Build(ids, 0, static_cast<int>(ids.size()), 0);
}

int PointKdTree::Build(std::vector<int>& ids, int begin, int end, int depth) {
  if (begin >= end) return -1;
  // Split on the widest axis of this subset at its median.
  Eigen::AlignedBox3d box;
  for (int i = begin; i < end; ++i) box.extend(points_[ids[i]]);
  int axis = 0;
  box.sizes().maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  std::nth_element(ids.begin() + begin, ids.begin() + mid, ids.begin() + end,
                   [&](int a, int b) { return points_[a][axis] < points_[b][axis]; });
  const int node = static_cast<int>(nodes_.size());
  nodes_.push_back({ids[mid], axis});
  const int left = Build(ids, begin, mid, depth + 1);
  const int right = Build(ids, mid + 1, end, depth + 1);
  nodes_[node].left = left;
  nodes_[node].right = right;
  return node;
}

void PointKdTree::Search(int node, const Eigen::Vector3d& q, int exclude, int* best,
                         double* best_d2) const {
  if (node < 0) return;
  const Node& n = nodes_[node];
  const Eigen::Vector3d& p = points_[n.point];
  if (n.point != exclude) {
    const double d2 = (p - q).squaredNorm();
    // `*best < 0`: take the first candidate even when distances overflow to infinity.
    if (d2 < *best_d2 || *best < 0) {
      *best_d2 = d2;
      *best = n.point;
    }
  }
  const double delta = q[n.axis] - p[n.axis];
  const int near = delta < 0 ? n.left : n.right;
  const int far = delta < 0 ? n.right : n.left;
  Search(near, q, exclude, best, best_d2);
  if (delta * delta < *best_d2 || *best < 0) Search(far, q, exclude, best, best_d2);
}

int PointKdTree::Nearest(const Eigen::Vector3d& q, int exclude) const {
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  Search(root_, q, exclude, &best, &best_d2);
  return best;
}

}  // namespace ihm::scoring
