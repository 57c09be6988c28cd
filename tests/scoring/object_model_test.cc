#include "scoring/object_model.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "tests/support/mesh_shapes.h"

namespace ihm::scoring {
namespace {

using testing::GridBox;
using testing::Prism;
using testing::VertexAt;

constexpr GeodesicMethod kMethods[] = {GeodesicMethod::kExact, GeodesicMethod::kHeat};

double Geodesic(ObjectModel& model, int from, int to, GeodesicMethod method) {
  return *model.MaxMinGeodesic({from}, {to}, method).value_m;
}

// Across an edge of a box the geodesic is the straight line of the unfolded faces.
TEST(Geodesics, UnfoldAcrossABoxEdge) {
  const TriangleMesh box = GridBox(0.1, 10);  // 1 cm grid
  ObjectModel model(box, Pose());
  const int a = VertexAt(box, {0.03, 0.05, 0.1});  // top face
  const int b = VertexAt(box, {0.1, 0.05, 0.04});  // right face, same y
  const int c = VertexAt(box, {0.1, 0.08, 0.06});  // right face, 3 cm further in y
  for (GeodesicMethod m : kMethods) {
    EXPECT_NEAR(Geodesic(model, a, b, m), 0.07 + 0.06, 1e-9) << GeodesicMethodName(m);
    EXPECT_NEAR(Geodesic(model, a, c, m), std::hypot(0.07 + 0.04, 0.03), 1e-9)
        << GeodesicMethodName(m);
    // Within one face it is the Euclidean distance.
    EXPECT_NEAR(Geodesic(model, b, c, m), std::hypot(0.03, 0.02), 1e-9) << GeodesicMethodName(m);
  }
}

// A prism is developable: unrolled, the distance between two side vertices k segments apart is
// the straight line over k chords and the height difference (the shorter way round).
TEST(Geodesics, UnrollAPrism) {
  const int segments = 48;
  const double radius = 0.04, height = 0.1,
               chord = 2 * radius * std::sin(std::numbers::pi / segments);
  const TriangleMesh prism = Prism(radius, height, segments, 20);
  ObjectModel model(prism, Pose());
  auto side = [&](int ring, int s) { return ring * segments + s; };
  for (GeodesicMethod m : kMethods) {
    EXPECT_NEAR(Geodesic(model, side(5, 0), side(5, 6), m), 6 * chord, 1e-9)
        << GeodesicMethodName(m);
    EXPECT_NEAR(Geodesic(model, side(2, 0), side(12, 9), m), std::hypot(9 * chord, 0.05), 1e-9);
    EXPECT_NEAR(Geodesic(model, side(10, 0), side(10, 40), m), 8 * chord, 1e-9);  // 8 the other way
  }
}

// The heat method alone is visibly off here; the default refinement must not be.
TEST(Geodesics, RefinementRemovesTheHeatMethodsError) {
  const TriangleMesh prism = Prism(0.04, 0.1, 48, 20);
  ObjectModel model(prism, Pose());
  const double exact = Geodesic(model, 2 * 48, 12 * 48 + 9, GeodesicMethod::kExact);
  const double rough = Geodesic(model, 2 * 48, 12 * 48 + 9, GeodesicMethod::kHeatUnrefined);
  const double refined = Geodesic(model, 2 * 48, 12 * 48 + 9, GeodesicMethod::kHeat);
  EXPECT_GT(std::abs(rough - exact), 1e-5);
  EXPECT_NEAR(refined, exact, 1e-9);
}

TEST(Geodesics, MaxOfMinOverSets) {
  const TriangleMesh box = GridBox(0.1, 10);
  ObjectModel model(box, Pose());
  const std::vector<int> sources = {VertexAt(box, {0.0, 0.0, 0.1}), VertexAt(box, {0.1, 0.1, 0.1})};
  const std::vector<int> queries = {VertexAt(box, {0.02, 0.0, 0.1}),
                                    VertexAt(box, {0.1, 0.05, 0.1})};
  // Nearest sources: 2 cm and 5 cm; the larger of the two is the answer.
  for (GeodesicMethod m : kMethods)
    EXPECT_NEAR(*model.MaxMinGeodesic(sources, queries, m).value_m, 0.05, 1e-9);
}

TEST(Geodesics, DiscAroundAContactIsExact) {
  const TriangleMesh box = GridBox(0.1, 20);  // 5 mm grid
  ObjectModel model(box, Pose());
  const std::vector<int> disc = model.GeodesicDisc({0.05, 0.05, 0.1}, 0.0101);
  // Grid points (i, j)·5 mm on the top face with i² + j² <= 4: 13 of them.
  EXPECT_EQ(disc.size(), 13u);
  for (int v : disc) EXPECT_LE((box.vertices[v] - Eigen::Vector3d(0.05, 0.05, 0.1)).norm(), 0.0101);
  // Around a corner the disc wraps onto the other faces.
  const std::vector<int> corner = model.GeodesicDisc({0.1, 0.1, 0.1}, 0.0051);
  EXPECT_EQ(corner.size(), 4u);  // the corner and one neighbour on each of its three edges
}

TEST(Geodesics, TwoPiecesAreUnreachableWithAReason) {
  TriangleMesh two = GridBox(0.02, 2);
  const TriangleMesh second = GridBox(0.02, 2);
  const int offset = static_cast<int>(two.vertices.size());
  for (const auto& v : second.vertices) two.vertices.push_back(v + Eigen::Vector3d(0.1, 0, 0));
  for (const auto& f : second.faces)
    two.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  ObjectModel model(two, Pose());
  EXPECT_EQ(model.components(), 2);
  for (GeodesicMethod m : kMethods) {
    const GeodesicResult r = model.MaxMinGeodesic({0}, {offset + 3}, m);
    EXPECT_FALSE(r.value_m.has_value());
    EXPECT_NE(r.reason.find("unreachable"), std::string::npos) << r.reason;
  }
}

TEST(GMin, GridSpacingAndCoincidentDuplicatesCountedOnce) {
  const TriangleMesh box = GridBox(0.1, 10);
  EXPECT_NEAR(ObjectModel(box, Pose()).g_min_m(), 0.01, 1e-12);
  // A duplicated vertex (same position, own index) must not make G_min zero.
  TriangleMesh dup = box;
  dup.vertices.push_back(dup.vertices[dup.faces[0][0]]);
  dup.faces[0][0] = static_cast<int>(dup.vertices.size()) - 1;
  ObjectModel with_duplicate(dup, Pose());
  EXPECT_NEAR(with_duplicate.g_min_m(), 0.01, 1e-12);
  // Geodesics still pass through the merged vertex.
  EXPECT_NEAR(
      *with_duplicate
           .MaxMinGeodesic({0}, {static_cast<int>(dup.vertices.size()) - 1}, GeodesicMethod::kExact)
           .value_m,
      (dup.vertices[0] - dup.vertices.back()).norm(), 1e-9);
}

TEST(ObjectModel, TheTaskFrameMovesTheMesh) {
  const TriangleMesh box = GridBox(0.1, 4);
  const ObjectModel model(box, Pose::FromTranslation({0.05, 0.05, 0.05}));  // O at the box centre
  EXPECT_TRUE(model.mesh().vertices[VertexAt(box, {0, 0, 0})].isApprox(
      Eigen::Vector3d(-0.05, -0.05, -0.05)));
  EXPECT_EQ(model.NearestVertex({0.049, 0.051, 0.06}), VertexAt(box, {0.1, 0.1, 0.1}));
}

}  // namespace
}  // namespace ihm::scoring

namespace ihm::scoring {
namespace {

// Absurd but finite input (a point 1e308 m away) must not break nearest-vertex queries.
TEST(ObjectModel, NearestVertexOfAFarAwayPoint) {
  const TriangleMesh box = testing::GridBox(0.1, 4);
  const ObjectModel model(box, Pose());
  const int v = model.NearestVertex({1e308, 0, 0});
  EXPECT_GE(v, 0);
  EXPECT_LT(v, static_cast<int>(box.vertices.size()));
}

}  // namespace
}  // namespace ihm::scoring
