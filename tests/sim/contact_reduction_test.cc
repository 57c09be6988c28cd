#include "sim/bullet/contact_reduction.h"

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

namespace ihm::sim {
namespace {

ContactCandidate At(double x, double y, bool held = false) {
  ContactCandidate c;
  c.normal_on_B_W = btVector3(0, 0, 1);
  c.point_on_B_W = btVector3(btScalar(x), btScalar(y), 0);
  c.distance = btScalar(-0.0001);
  c.held = held;
  return c;
}

std::vector<btVector3> Chosen(const std::vector<ContactCandidate>& candidates) {
  std::vector<btVector3> out;
  for (int i : SpanningContacts(candidates)) out.push_back(candidates[i].point_on_B_W);
  return out;
}

bool Has(const std::vector<btVector3>& points, double x, double y) {
  return std::any_of(points.begin(), points.end(), [&](const btVector3& p) {
    return p.distance(btVector3(btScalar(x), btScalar(y), 0)) < 1e-7;
  });
}

// A pad's patch clipped against several hull pieces: a grid of points; the four corners span it.
TEST(SpanningContacts, KeepsTheCornersOfAPatch) {
  std::vector<ContactCandidate> grid;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 3; ++j) grid.push_back(At(0.004 * i, 0.005 * j));
  }
  const auto chosen = Chosen(grid);
  ASSERT_EQ(chosen.size(), 4u);
  for (const auto& [x, y] :
       {std::pair(0.0, 0.0), std::pair(0.016, 0.0), std::pair(0.0, 0.01), std::pair(0.016, 0.01)}) {
    EXPECT_TRUE(Has(chosen, x, y)) << x << ", " << y;
  }
}

// A cylinder on a pad touches along a line: its two ends, nothing beside it.
TEST(SpanningContacts, KeepsTheEndsOfALine) {
  std::vector<ContactCandidate> line;
  for (int i = 0; i < 7; ++i) line.push_back(At(0.003 * i, 0.001 * i));
  const auto chosen = Chosen(line);
  ASSERT_EQ(chosen.size(), 2u);
  EXPECT_TRUE(Has(chosen, 0.0, 0.0));
  EXPECT_TRUE(Has(chosen, 0.018, 0.006));
}

// Of two corners a hair apart, the one the manifold holds stays, so its anchor is kept; a corner
// clearly farther out wins all the same.
TEST(SpanningContacts, PrefersAHeldPointInANearTie) {
  std::vector<ContactCandidate> patch = {At(0, 0), At(0.01, 0), At(0, 0.01), At(0.01, 0.01),
                                         At(0.005, 0.005)};
  patch.push_back(At(0.01002, 0.01002));  // new, 20 µm out
  patch[3].held = true;                   // held
  EXPECT_TRUE(Has(Chosen(patch), 0.01, 0.01));
  EXPECT_FALSE(Has(Chosen(patch), 0.01002, 0.01002));
  patch.back() = At(0.0105, 0.0105);  // new, 0.5 mm out
  EXPECT_TRUE(Has(Chosen(patch), 0.0105, 0.0105));
  EXPECT_FALSE(Has(Chosen(patch), 0.01, 0.01));
}

// A pad tilted on a face touches along one edge; the clipping also gives the points of the face
// about to touch. The four go where the load is, not to the far corners that carry nothing.
TEST(SpanningContacts, SpansThePointsInContact) {
  std::vector<ContactCandidate> patch;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 3; ++j) {
      patch.push_back(At(0.004 * i, 0.005 * j));
      patch.back().distance =
          btScalar(i < 2 ? -0.0001 : 0.0002 * i);  // in contact along x = 0 .. 0.004
    }
  }
  const auto chosen = Chosen(patch);
  ASSERT_EQ(chosen.size(), 4u);
  for (const btVector3& p : chosen) EXPECT_LE(p.x(), 0.004 + 1e-7);
  for (ContactCandidate& c : patch)
    c.distance = btScalar(0.0001);  // none in contact: the whole patch
  EXPECT_TRUE(Has(Chosen(patch), 0.016, 0.01));
}

TEST(SpanningContacts, KeepsFourOrFewerAsTheyAre) {
  const std::vector<ContactCandidate> few = {At(0, 0), At(0.001, 0), At(0.002, 0)};
  EXPECT_EQ(SpanningContacts(few), (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(SpanningContacts({}).empty());
}

}  // namespace
}  // namespace ihm::sim
