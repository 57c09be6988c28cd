#pragma once
// A k-d tree over points for scoring (nearest vertex, "min-vertex" of the paper's Algorithm 1),
// built once per object and only read afterwards. The triangle hierarchy is core/triangle_bvh.h.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/mesh.h"
#include "core/triangle_bvh.h"

namespace ihm::scoring {

class PointKdTree {
 public:
  explicit PointKdTree(std::vector<Eigen::Vector3d> points);

  // Index of the point nearest to q; with `exclude` >= 0 that index is skipped. -1 when empty.
  int Nearest(const Eigen::Vector3d& q, int exclude = -1) const;
  const std::vector<Eigen::Vector3d>& points() const { return points_; }

 private:
  struct Node {
    int point;      // index into points_
    int axis;       // split axis 0..2
    int left = -1;  // node indices
    int right = -1;
  };
  int Build(std::vector<int>& ids, int begin, int end, int depth);
  void Search(int node, const Eigen::Vector3d& q, int exclude, int* best, double* best_d2) const;

  std::vector<Eigen::Vector3d> points_;
  std::vector<Node> nodes_;
  int root_ = -1;
};

}  // namespace ihm::scoring
