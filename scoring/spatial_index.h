#pragma once
// Spatial indices for scoring: a k-d tree over points (nearest vertex, "min-vertex" of the
// paper's Algorithm 1) and a bounding-volume hierarchy over triangles (candidate face pairs of
// intersect()). Both are built once per object and only read afterwards.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/mesh.h"

namespace ihm::scoring {

class PointKdTree {
 public:
  explicit PointKdTree(std::vector<Eigen::Vector3d> points);

  // Index of the point nearest to q; with `exclude` >= 0 that index is skipped. -1 when empty.
  int Nearest(const Eigen::Vector3d& q, int exclude = -1) const;
  const std::vector<Eigen::Vector3d>& points() const { return points_; }

 private:
  struct Node {
    int point;       // index into points_
    int axis;        // split axis 0..2
    int left = -1;   // node indices
    int right = -1;
  };
  int Build(std::vector<int>& ids, int begin, int end, int depth);
  void Search(int node, const Eigen::Vector3d& q, int exclude, int* best, double* best_d2) const;

  std::vector<Eigen::Vector3d> points_;
  std::vector<Node> nodes_;
  int root_ = -1;
};

class TriangleBvh {
 public:
  explicit TriangleBvh(const TriangleMesh& mesh);

  // Faces whose bounding box overlaps `box` (appended to *faces).
  void Overlapping(const Eigen::AlignedBox3d& box, std::vector<int>* faces) const;

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    int first = 0;   // leaf: range in order_
    int count = 0;   // 0 for inner nodes
    int left = -1, right = -1;
  };
  int Build(int begin, int end);

  std::vector<Eigen::AlignedBox3d> face_boxes_;
  std::vector<Eigen::Vector3d> centroids_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
  int root_ = -1;
};

}  // namespace ihm::scoring
