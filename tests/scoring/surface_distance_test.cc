#include "scoring/surface_distance.h"

#include <gtest/gtest.h>

#include "tests/support/mesh_shapes.h"

namespace ihm::scoring {
namespace {

TriangleMesh BoxAt(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh unit = testing::GridBox(1.0, 1);
  for (auto& v : unit.vertices) v = lo + v.cwiseProduct(hi - lo);
  return unit;
}

TEST(SurfaceDistance, IdenticalSurfacesAreZeroApart) {
  const TriangleMesh cube = BoxAt({0, 0, 0}, {0.03, 0.03, 0.03});
  const SurfaceDistance d = VisualToHullsDistance(cube, {cube}, 5000);
  EXPECT_LT(d.hausdorff_m(), 1e-9);
}

TEST(SurfaceDistance, AnInflatedHullIsFartherAtItsCorners) {
  const TriangleMesh cube = BoxAt({0, 0, 0}, {0.03, 0.03, 0.03});
  const TriangleMesh hull = BoxAt({-0.002, -0.002, -0.002}, {0.032, 0.032, 0.032});
  const SurfaceDistance d = VisualToHullsDistance(cube, {hull}, 20000);
  // Every visual point is 2 mm inside a hull face; the hull's corners are 2·√3 mm from the cube's.
  EXPECT_NEAR(d.visual_to_collision_max_m, 0.002, 1e-6);
  EXPECT_NEAR(d.collision_to_visual_max_m, 0.002 * std::sqrt(3.0), 3e-4);
  EXPECT_NEAR(d.mean_m, 0.002, 3e-4);
}

TEST(SurfaceDistance, FacesInsideAnotherHullAreNotSurface) {
  // Two overlapping boxes whose union is the cube: their inner faces are interior.
  const TriangleMesh cube = BoxAt({0, 0, 0}, {0.03, 0.03, 0.03});
  const std::vector<TriangleMesh> hulls = {BoxAt({0, 0, 0}, {0.02, 0.03, 0.03}),
                                           BoxAt({0.01, 0, 0}, {0.03, 0.03, 0.03})};
  // Hull points within the 0.1 mm interior tolerance of the other hull still count as surface.
  EXPECT_LT(VisualToHullsDistance(cube, hulls, 20000).hausdorff_m(), 2e-4);
}

}  // namespace
}  // namespace ihm::scoring
