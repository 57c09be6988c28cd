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
  EXPECT_NEAR(EnclosedVolume(pieces[0].hull), 0.05 * 0.05 * 0.05,
              1e-10);  // Bullet's hulls are float
  EXPECT_LT(pieces[0].error_m, 1e-6);
}

// A prism: `outline` (counter-clockwise in x-y, star-shaped from its first point) from z = 0 to
// z = height.
TriangleMesh Extruded(const std::vector<Eigen::Vector2d>& outline, double height) {
  TriangleMesh prism;
  const int n = static_cast<int>(outline.size());
  for (double z : {0.0, height}) {
    for (const auto& p : outline) prism.vertices.emplace_back(p.x(), p.y(), z);
  }
  // Bottom and top as fans from the first point, then the sides.
  for (int i = 1; i + 1 < n; ++i) {
    prism.faces.push_back({0, i + 1, i});
    prism.faces.push_back({n, n + i, n + i + 1});
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    prism.faces.push_back({i, j, n + j});
    prism.faces.push_back({i, n + j, n + i});
  }
  return prism;
}

// An L of two boxes: its hull would bridge the inner corner by 2 cm, so it must be split. In x-y,
// a 4 × 4 cm square less its 2 × 2 cm upper-right quarter, 1 cm thick.
TriangleMesh LShape() {
  return Extruded({{0, 0}, {0.04, 0}, {0.04, 0.02}, {0.02, 0.02}, {0.02, 0.04}, {0, 0.04}}, 0.01);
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

// A 4 × 4 × 1 cm block with a V slot 4 mm wide and 3 cm deep down the middle of its top face.
TriangleMesh SlottedBlock() {
  return Extruded(
      {{0.02, 0.01}, {0.018, 0.04}, {0, 0.04}, {0, 0}, {0.04, 0}, {0.04, 0.04}, {0.022, 0.04}},
      0.01);
}

TEST(ConvexDecomposition, ASlotUnderAFlushHullFaceIsSplitOut) {
  // The block's hull closes the slot with a face flush with the top. That face's samples are 2 mm
  // from the slot's rims, but in the plane of the top face, whose normal calls them on the surface;
  // the rim edges' pseudo-normals call them outside.
  const TriangleMesh block = SlottedBlock();
  ASSERT_NEAR(EnclosedVolume(block), (0.04 * 0.04 - 0.5 * 0.004 * 0.03) * 0.01, 1e-12);
  const auto pieces = DecomposeConvex(block);
  EXPECT_GE(pieces.size(), 2u);
  EXPECT_LE(pieces.size(), 8u);
  double volume = 0.0;
  for (const auto& p : pieces) {
    EXPECT_LE(p.error_m, DecompositionOptions{}.tolerance_m);
    volume += EnclosedVolume(p.hull);
  }
  // Bridged, the slot would add 4 % of the volume; thinning the hulls takes up to 0.5 mm off.
  EXPECT_LT(volume, 1.005 * EnclosedVolume(block));
  EXPECT_GT(volume, 0.97 * EnclosedVolume(block));
}

TEST(ConvexDecomposition, IsDeterministic) {
  const TriangleMesh ell = LShape();
  const auto a = DecomposeConvex(ell), b = DecomposeConvex(ell);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].hull.vertices, b[i].hull.vertices);
}

}  // namespace
}  // namespace ihm::sim
