#include "sim/planar_geometry.h"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "tests/support/mesh_shapes.h"

namespace ihm::sim {
namespace {

bool IsConvexCcw(const Polygon2& p) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d a = p[(i + 1) % p.size()] - p[i],
                          b = p[(i + 2) % p.size()] - p[(i + 1) % p.size()];
    if (a.x() * b.y() - a.y() * b.x() <= 0.0) return false;
  }
  return true;
}

// The cube [-h, h]^3 placed at X_PA.
TriangleMesh Cube(double h, const Pose& X_PA) {
  TriangleMesh cube = testing::GridBox(2 * h, 1);
  for (auto& v : cube.vertices) v = X_PA * (v - Eigen::Vector3d::Constant(h));
  return cube;
}

TEST(PlanarGeometry, SplitsAPoseIntoItsPlanarPartAndTheRest) {
  const PlanarPose planar{0.1, -0.2, 2.5};
  const Pose attitude({0, 0, 0.03}, Eigen::Quaterniond(Eigen::AngleAxisd(
                                        0.3, Eigen::Vector3d(1, 2, 0).normalized())));
  const Pose X = planar.ToPose() * attitude;
  const SplitPose split = SplitInPlane(X);
  EXPECT_NEAR(split.planar.x, 0.1, 1e-12);
  EXPECT_NEAR(split.planar.y, -0.2, 1e-12);
  EXPECT_NEAR(split.planar.theta, 2.5, 1e-9);
  EXPECT_TRUE((split.planar.ToPose() * split.attitude).IsApprox(X, 1e-9));
  // The attitude has no turn about z.
  EXPECT_NEAR(split.attitude.rotation().z(), 0.0, 1e-12);
  // A pose in the plane has none at all.
  EXPECT_TRUE(SplitInPlane(planar.ToPose()).attitude.IsApprox(Pose(), 1e-12));
}

TEST(PlanarGeometry, PadPlaneIsVerticalWithYUp) {
  const Eigen::Vector3d g(0, 0, -9.81);
  // Closing axis along world y: the plane is the world's x-z plane.
  const Pose X_WH({0.5, 0, 0.3},
                  Eigen::Quaterniond(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX())));
  const auto X_WP = PadPlaneFrame(X_WH, g, 1e-3);
  ASSERT_TRUE(X_WP);
  EXPECT_TRUE(
      (X_WP->rotation() * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE(
      (X_WP->rotation() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(X_WP->translation().isApprox(X_WH.translation()));
  // A vertical closing axis leaves no gravity in the plane.
  EXPECT_FALSE(PadPlaneFrame(Pose(), g, 1e-3));
  // Weightless, any closing axis has a plane; y is the world's z where it can be.
  const auto weightless = PadPlaneFrame(X_WH, Eigen::Vector3d::Zero(), 1e-3);
  ASSERT_TRUE(weightless);
  EXPECT_TRUE((weightless->rotation() * Eigen::Vector3d::UnitY())
                  .isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  const auto vertical = PadPlaneFrame(Pose(), Eigen::Vector3d::Zero(), 1e-3);
  ASSERT_TRUE(vertical);
  EXPECT_NEAR((vertical->rotation() * Eigen::Vector3d::UnitZ()).dot(Eigen::Vector3d::UnitZ()), 1.0,
              1e-12);
}

TEST(PlanarGeometry, ConvexHullDropsInnerAndCollinearPoints) {
  const Polygon2 hull =
      ConvexHull2({{0, 0}, {1, 0}, {0.5, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0, 0.5}});
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_NEAR(Area(hull), 1.0, 1e-12);
  EXPECT_TRUE(IsConvexCcw(hull));
  EXPECT_TRUE(ConvexHull2({{0, 0}, {1, 1}, {2, 2}}).empty());
}

TEST(PlanarGeometry, SectionOfATurnedCubeIsItsDiagonalRectangle) {
  // A 2 cm cube turned 45 degrees about x: the plane z = 0 cuts it along a 2 x 2.83 cm rectangle.
  const TriangleMesh cube = Cube(
      0.01,
      Pose({0, 0, 0}, Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitX()))));
  const Polygon2 section = SectionAtZ0(cube);
  EXPECT_NEAR(Area(section), 0.02 * 0.02 * std::sqrt(2.0), 1e-9);
  EXPECT_TRUE(IsConvexCcw(section));
  // Its shadow is the same rectangle; a cube beside the plane has a shadow and no section.
  EXPECT_NEAR(Area(ShadowOfHull(cube)), 0.02 * 0.02 * std::sqrt(2.0), 1e-9);
  const TriangleMesh beside = Cube(0.01, Pose::FromTranslation({0, 0, 0.05}));
  EXPECT_TRUE(SectionAtZ0(beside).empty());
  EXPECT_NEAR(Area(ShadowOfHull(beside)), 4e-4, 1e-12);
}

TEST(PlanarGeometry, SplitsAPolygonWithinTheVertexLimit) {
  Polygon2 circle;
  for (int i = 0; i < 20; ++i)
    circle.emplace_back(std::cos(2 * M_PI * i / 20), std::sin(2 * M_PI * i / 20));
  const std::vector<Polygon2> pieces = SplitConvex(circle, 8);
  double area = 0.0;
  for (const auto& piece : pieces) {
    EXPECT_LE(piece.size(), 8u);
    EXPECT_TRUE(IsConvexCcw(piece));
    area += Area(piece);
  }
  EXPECT_NEAR(area, Area(circle), 1e-12);
  EXPECT_EQ(SplitConvex(Polygon2(circle.begin(), circle.begin() + 6), 8).size(), 1u);
}

TEST(PlanarGeometry, ShadowOfABoxAndOfACylinder) {
  ShapePart box;
  box.box_size_m = {0.02, 0.04, 0.06};
  const PartShadow upright = ShadowOf(box, Pose::FromTranslation({0.1, 0, 0.01}));
  EXPECT_NEAR(Area(upright.outline), 0.02 * 0.04, 1e-12);
  EXPECT_NEAR(upright.depth.low, -0.02, 1e-12);
  EXPECT_NEAR(upright.depth.high, 0.04, 1e-12);
  // Tilted about y the shadow widens to 2·(0.01 cos + 0.03 sin) in x.
  const double a = 0.4;
  const PartShadow tilted = ShadowOf(
      box, Pose({0, 0, 0}, Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()))));
  EXPECT_NEAR(Area(tilted.outline), 2 * (0.01 * std::cos(a) + 0.03 * std::sin(a)) * 0.04, 1e-10);
  ShapePart peg;
  peg.kind = ShapePart::Kind::kCylinder;
  peg.cylinder_diameter_m = 0.02;
  peg.cylinder_length_m = 0.2;
  // Along z it leaves a disc (a 16-gon); lying in the plane, a rectangle.
  EXPECT_NEAR(Area(ShadowOf(peg, Pose()).outline), 0.5 * 16 * 0.01 * 0.01 * std::sin(2 * M_PI / 16),
              1e-10);  // points snapped to 1 nm
  const PartShadow lying = ShadowOf(
      peg,
      Pose({0, 0, 0}, Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()))));
  EXPECT_NEAR(Area(lying.outline), 0.2 * 0.02, 1e-6);
  EXPECT_NEAR(lying.depth.high - lying.depth.low, 0.02, 1e-9);
}

TEST(PlanarGeometry, DepthAlongZOfAUnionOfHulls) {
  const DepthField hulls({Cube(0.01, Pose()), Cube(0.01, Pose::FromTranslation({0.015, 0, 0.02}))});
  const auto inside_one = hulls.At({-0.005, 0.0});
  ASSERT_TRUE(inside_one);
  EXPECT_NEAR(inside_one->low, -0.01, 1e-12);
  EXPECT_NEAR(inside_one->high, 0.01, 1e-12);
  const auto both = hulls.At({0.008, 0.002});
  ASSERT_TRUE(both);
  EXPECT_NEAR(both->low, -0.01, 1e-12);
  EXPECT_NEAR(both->high, 0.03, 1e-12);
  EXPECT_FALSE(hulls.At({0.05, 0.0}));
}

PlanarPiece Square(double x0, double y0, double side, DepthRange depth) {
  return {{{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}}, depth};
}

TEST(PlanarGeometry, MergesPiecesThatMakeAConvexWholeOfLikeDepth) {
  // Four squares in a row make one bar; a fifth on top of its middle would make a T, and stays
  // apart; a sixth in the row but much deeper stays apart too.
  std::vector<PlanarPiece> pieces;
  for (int i = 0; i < 4; ++i) pieces.push_back(Square(0.01 * i, 0.0, 0.01, {-0.01, 0.01}));
  pieces.push_back(Square(0.015, 0.01, 0.01, {-0.01, 0.01}));
  pieces.push_back(Square(0.04, 0.0, 0.01, {-0.05, 0.05}));
  const std::vector<PlanarPiece> merged = MergePieces(pieces, 0.0005);
  ASSERT_EQ(merged.size(), 3u);
  double area = 0.0;
  for (const auto& piece : merged) {
    EXPECT_TRUE(IsConvexCcw(piece.outline));
    area += Area(piece.outline);
  }
  EXPECT_NEAR(area, 6 * 1e-4, 1e-12);
  EXPECT_NEAR(Area(merged[0].outline), 4e-4, 1e-12);  // the bar
}

}  // namespace
}  // namespace ihm::sim
