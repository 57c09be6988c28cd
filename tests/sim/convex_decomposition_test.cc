#include "sim/convex_decomposition.h"

#include <gtest/gtest.h>

#include "tests/support/mesh_shapes.h"

namespace ihm::sim {
namespace {

TEST(ConvexDecomposition, AConvexBoxIsOneHullOfItsCorners) {
  const TriangleMesh box = testing::GridBox(0.05, 5);
  const auto pieces = DecomposeConvex(box);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].hull.vertices.size(), 8u);  // thinning keeps only the corners
  EXPECT_NEAR(EnclosedVolume(pieces[0].hull), 0.05 * 0.05 * 0.05, 1e-10);  // Bullet's hulls are float
  EXPECT_LT(pieces[0].error_m, 1e-6);
}

// An L of two boxes: its hull would bridge the inner corner by 2 cm, so it must be split.
TriangleMesh LShape() {
  TriangleMesh ell;
  // Outline in x-y (counter-clockwise), extruded 1 cm in z: a 4 × 4 cm square less its 2 × 2 cm
  // upper-right quarter.
  const std::vector<Eigen::Vector2d> outline = {{0, 0}, {0.04, 0}, {0.04, 0.02}, {0.02, 0.02}, {0.02, 0.04}, {0, 0.04}};
  const int n = static_cast<int>(outline.size());
  for (double z : {0.0, 0.01}) {
    for (const auto& p : outline) ell.vertices.emplace_back(p.x(), p.y(), z);
  }
  // Bottom and top as fans from vertex 0 (the outline is star-shaped from it), then the sides.
  for (int i = 1; i + 1 < n; ++i) {
    ell.faces.push_back({0, i + 1, i});
    ell.faces.push_back({n, n + i, n + i + 1});
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    ell.faces.push_back({i, j, n + j});
    ell.faces.push_back({i, n + j, n + i});
  }
  return ell;
}

TEST(ConvexDecomposition, AnLShapeIsSplitAtItsInnerCorner) {
  const TriangleMesh ell = LShape();
  ASSERT_NEAR(EnclosedVolume(ell), 0.0012 * 0.01, 1e-12);
  const auto pieces = DecomposeConvex(ell);
  ASSERT_GE(pieces.size(), 2u);
  double volume = 0.0;
  for (const auto& p : pieces) {
    EXPECT_LE(p.error_m, DecompositionOptions{}.tolerance_m);
    volume += EnclosedVolume(p.hull);
  }
  // The pieces cover the L, bridging nothing deeper than the tolerance: within 1 % of its volume.
  EXPECT_NEAR(volume, EnclosedVolume(ell), 0.01 * EnclosedVolume(ell));
}

TEST(ConvexDecomposition, IsDeterministic) {
  const TriangleMesh ell = LShape();
  const auto a = DecomposeConvex(ell), b = DecomposeConvex(ell);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].hull.vertices, b[i].hull.vertices);
}

}  // namespace
}  // namespace ihm::sim
