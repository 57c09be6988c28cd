#pragma once
// Geometry of the planar mode (sim/box2d/): the pad plane of hand 0 as frame P (z = the closing
// axis, y = up, x = y × z), poses split into their in-plane part and the rest, and the 2-D shapes
// that 3-D bodies leave in that plane. No engine types; tested in tests/sim/planar_geometry_test.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/log.h"
#include "core/mesh.h"
#include "core/pose.h"

namespace ihm::sim {

// An SE(2) pose in the plane: x, y (m) and the turn θ about the plane's normal (rad).
struct PlanarPose {
  double x = 0.0, y = 0.0, theta = 0.0;
  Pose ToPose() const;  // the same as a pose in P: a turn about z and a shift in z = 0
};

// X_PA = planar · attitude, where planar turns about z and shifts in z = 0, and attitude is what
// is left: a tilt of z (no turn about it) and a shift along z. A pose already in the plane has
// the identity attitude.
struct SplitPose {
  PlanarPose planar;
  Pose attitude;
};
SplitPose SplitInPlane(const Pose& X_PA);

// The plane frame for a hand pose: origin at the hand, z its closing axis, y against gravity.
// Empty when the closing axis is not horizontal within `tolerance_rad`. Without gravity, y is
// the world's z (or x) made square to the closing axis.
std::optional<Pose> PadPlaneFrame(const Pose& X_WH, const Eigen::Vector3d& gravity_W,
                                  double tolerance_rad);

// A counter-clockwise convex polygon in the plane (m).
using Polygon2 = std::vector<Eigen::Vector2d>;

// The convex hull of points, counter-clockwise, without collinear points; empty below 3 points.
Polygon2 ConvexHull2(std::vector<Eigen::Vector2d> points);

// A convex polyhedron's section by the plane z = 0 (the hull's vertices in P); empty when the
// plane misses it or the section has no area.
Polygon2 SectionAtZ0(const TriangleMesh& hull_P);

// A convex polyhedron's shadow on the plane: the hull of its vertices projected along z.
Polygon2 ShadowOfHull(const TriangleMesh& hull_P);

// A convex polygon with the vertices dropped whose corner cut (the vertex's distance from the
// chord that replaces it) is under max_cut_m, smallest first: fewer vertices, an outline at most
// that much inside the original.
Polygon2 SimplifyConvex(Polygon2 polygon, double max_cut_m);

// A convex polygon cut into convex pieces of at most max_vertices vertices (a fan from vertex 0).
std::vector<Polygon2> SplitConvex(const Polygon2& polygon, int max_vertices);

// Where a solid spans along z: [low, high] (m).
struct DepthRange {
  double low = 0.0, high = 0.0;
  bool Overlaps(const DepthRange& other, double by_m) const {
    return std::min(high, other.high) - std::max(low, other.low) > by_m;
  }
};

// The shadow a part leaves in the plane (its outline projected along z, convex) and its depth.
struct PartShadow {
  Polygon2 outline;
  DepthRange depth;
};
// For a box or a cylinder part placed at X_PS (its frame in P); a cylinder is sampled with 16
// points per end.
PartShadow ShadowOf(const ShapePart& part, const Pose& X_PS);

// A union of convex hulls (in P), ready for asking how far it spans along lines parallel to z.
class DepthField {
 public:
  explicit DepthField(std::vector<TriangleMesh> hulls_P);
  // Along the line through (x, y); empty when it misses every hull.
  std::optional<DepthRange> At(const Eigen::Vector2d& xy) const;

 private:
  struct Hull {
    TriangleMesh mesh;
    Eigen::Vector2d low, high;  // its shadow's bounding box
  };
  std::vector<Hull> hulls_;
};

// A convex piece of a planar body: its outline and the depth it spans.
struct PlanarPiece {
  Polygon2 outline;
  DepthRange depth;
};
double Area(const Polygon2& polygon);
// Pieces merged two at a time where the convex hull of the pair adds no more area than a strip
// max_bridge_m wide along its diameter (it bridges no deeper concavity) and their depths are
// alike (the merged one no deeper than the shallower of the two plus 2 · max_bridge_m). Fewer
// pieces, fewer contacts for Box2D to find: the spatula's 111 hulls leave a handful.
std::vector<PlanarPiece> MergePieces(std::vector<PlanarPiece> pieces, double max_bridge_m);

}  // namespace ihm::sim
