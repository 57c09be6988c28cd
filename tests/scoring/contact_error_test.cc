#include "scoring/contact_error.h"

#include <gtest/gtest.h>

#include "tests/support/mesh_shapes.h"

namespace ihm::scoring {
namespace {

using testing::GridBox;
using testing::VertexAt;

// A 1 cm × 1 cm × 2 mm finger pad, centred on its frame, pad face at z = −1 mm.
TriangleMesh Pad() {
  TriangleMesh pad = GridBox(1.0, 1);
  for (auto& v : pad.vertices)
    v = Eigen::Vector3d((v.x() - 0.5) * 0.01, (v.y() - 0.5) * 0.01, (v.z() - 0.5) * 0.002);
  return pad;
}

TEST(IntersectionPoints, TouchingWithinToleranceCountsAndFartherDoesNot) {
  const TriangleMesh box = GridBox(0.1, 10);
  const ObjectModel model(box, Pose());
  auto pad_at = [&](double gap) {
    TriangleMesh pad = Pad();
    for (auto& v : pad.vertices)
      v += Eigen::Vector3d(0.05, 0.05, 0.1 + 0.001 + gap);  // pad face gap above the top
    return pad;
  };
  EXPECT_FALSE(
      model.IntersectionPoints(pad_at(0.0005), kTouchTolerance_m).empty());  // 0.5 mm: touching
  EXPECT_TRUE(model.IntersectionPoints(pad_at(0.0015), kTouchTolerance_m).empty());  // 1.5 mm: not
  // Penetrating by 0.5 mm: the pierce points lie on the top face.
  const auto points = model.IntersectionPoints(pad_at(-0.0005), kTouchTolerance_m);
  ASSERT_FALSE(points.empty());
  for (const auto& p : points) {
    EXPECT_NEAR(p.z(), 0.1, 1e-12);
    EXPECT_LE((p.head<2>() - Eigen::Vector2d(0.05, 0.05)).cwiseAbs().maxCoeff(), 0.005 + 1e-9);
  }
}

TEST(ContactRegionError, ReachedContactOutsideTheRegion) {
  const TriangleMesh box = GridBox(0.1, 10);
  ObjectModel model(box, Pose());
  // Region: the top-face vertex at (2, 5) cm; reached: a pad pressed at (5, 5) cm and a point on
  // the right face at (10, 5, 7) cm.
  const std::vector<int> region = {VertexAt(box, {0.02, 0.05, 0.1})};
  TriangleMesh pad = Pad();
  for (auto& v : pad.vertices) v += Eigen::Vector3d(0.05, 0.05, 0.1 + 0.0005);
  std::vector<int> reached;
  for (const auto& p : model.IntersectionPoints(pad, kTouchTolerance_m))
    reached.push_back(model.NearestVertex(p));
  reached.push_back(VertexAt(box, {0.1, 0.05, 0.07}));
  const ContactError e = ContactRegionError(model, region, reached, GeodesicMethod::kHeat);
  // Euclidean: the farthest reached vertex is the side point, √(8² + 3²) cm away; along the
  // surface 8 + 3 = 11 cm. The pad's own vertices (up to 4 cm away) are nearer.
  EXPECT_NEAR(*e.g_euc_m, std::hypot(0.08, 0.03), 1e-12);
  EXPECT_NEAR(*e.g_geo_m, 0.11, 1e-9);
}

TEST(ContactRegionError, InsideTheRegionIsZero) {
  const TriangleMesh box = GridBox(0.1, 10);
  ObjectModel model(box, Pose());
  const std::vector<int> region = model.GeodesicDisc({0.05, 0.05, 0.1}, 0.02);
  const ContactError e =
      ContactRegionError(model, region, {VertexAt(box, {0.06, 0.05, 0.1})}, GeodesicMethod::kHeat);
  EXPECT_EQ(*e.g_euc_m, 0.0);
  EXPECT_EQ(*e.g_geo_m, 0.0);
}

TEST(ContactRegionError, EmptySetsGiveNullWithReason) {
  const TriangleMesh box = GridBox(0.1, 4);
  ObjectModel model(box, Pose());
  const ContactError no_reached = ContactRegionError(model, {0}, {}, GeodesicMethod::kHeat);
  EXPECT_FALSE(no_reached.g_euc_m.has_value());
  EXPECT_NE(no_reached.g_geo_reason.find("no reached contact"), std::string::npos);
  const ContactError no_region = ContactRegionError(model, {}, {0}, GeodesicMethod::kExact);
  EXPECT_NE(no_region.g_euc_reason.find("desired contact region"), std::string::npos);
}

}  // namespace
}  // namespace ihm::scoring
