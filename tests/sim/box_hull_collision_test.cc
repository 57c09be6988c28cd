#include "sim/bullet/box_hull_collision.h"

#include <cmath>
#include <random>
#include <vector>

#include <BulletCollision/NarrowPhaseCollision/btPolyhedralContactClipping.h>
#include <gtest/gtest.h>

namespace ihm::sim {
namespace {

struct NoContacts : btDiscreteCollisionDetectorInterface::Result {
  void setShapeIdentifiersA(int, int) override {}
  void setShapeIdentifiersB(int, int) override {}
  void addContactPoint(const btVector3&, const btVector3&, btScalar) override {}
};

btQuaternion RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  btQuaternion q(btScalar(normal(rng)), btScalar(normal(rng)), btScalar(normal(rng)),
                 btScalar(normal(rng)));
  return q.normalized();
}

// How deep A is in B along the unit axis n, the shallower of n and -n, computed from every vertex:
// what Bullet's SAT minimises. Negative when n separates them.
double DepthAlong(const btConvexPolyhedron& a, const btTransform& X_WA, const btConvexPolyhedron& b,
                  const btTransform& X_WB, const btVector3& n) {
  double min_a = 1e30, max_a = -1e30, min_b = 1e30, max_b = -1e30;
  for (int i = 0; i < a.m_vertices.size(); ++i) {
    const double s = n.dot(X_WA * a.m_vertices[i]);
    min_a = std::min(min_a, s);
    max_a = std::max(max_a, s);
  }
  for (int i = 0; i < b.m_vertices.size(); ++i) {
    const double s = n.dot(X_WB * b.m_vertices[i]);
    min_b = std::min(min_b, s);
    max_b = std::max(max_b, s);
  }
  return std::min(max_a - min_b, max_b - min_a);
}

std::unique_ptr<btConvexHullShape> RandomHull(std::mt19937_64& rng, int points,
                                              const btVector3& half_size) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  auto hull = std::make_unique<btConvexHullShape>();
  for (int i = 0; i < points; ++i) {
    hull->addPoint(
        btVector3(btScalar(half_size.x() * uniform(rng)), btScalar(half_size.y() * uniform(rng)),
                  btScalar(half_size.z() * uniform(rng))),
        false);
  }
  hull->setMargin(0.0005f);  // before the AABB, which takes the margin in
  hull->recalcLocalAabb();
  hull->initializePolyhedralFeatures();
  return hull;
}

std::unique_ptr<btBoxShape>
Pad() {  // a YuMi finger pad, 45 x 12 x 6 mm, 0.5 mm margin as the world builds it
  auto box = std::make_unique<btBoxShape>(btVector3(0.0225f, 0.006f, 0.003f));
  box->setMargin(0.0005f);
  box->initializePolyhedralFeatures();
  return box;
}

TEST(PolyhedronFeatures, AreClosedForABoxAndAHull) {
  const auto box = Pad();
  const PolyhedronFeatures f = FeaturesOf(*box->getConvexPolyhedron());
  EXPECT_TRUE(f.closed);
  EXPECT_EQ(f.face_normals.size(), 6u);
  EXPECT_EQ(f.edges.size(), 12u);
  // A box's faces come in three pairs of exactly opposite normals, each pair measured in one pass.
  ASSERT_EQ(f.opposite_faces.size(), 3u);
  for (const auto& [face, opposite] : f.opposite_faces) {
    ASSERT_GE(opposite, 0);
    EXPECT_EQ(f.face_normals[opposite], -f.face_normals[face]);
  }
  EXPECT_EQ(f.vertex_columns.x.size(), 8u);
  EXPECT_EQ(f.normal_columns.x.size(), 8u);  // 6 padded to a multiple of 4
  EXPECT_EQ(f.normal_columns.z[6], f.face_normals[0].z());
  std::mt19937_64 rng(3);
  const auto hull = RandomHull(rng, 60, btVector3(0.02f, 0.015f, 0.01f));
  const btConvexPolyhedron& p = *hull->getConvexPolyhedron();
  const PolyhedronFeatures g = FeaturesOf(p);
  ASSERT_TRUE(g.closed);
  // Euler's formula for a closed convex polyhedron, and every edge between two different faces.
  EXPECT_EQ(p.m_vertices.size() - static_cast<int>(g.edges.size()) +
                static_cast<int>(g.face_normals.size()),
            2);
  for (const auto& e : g.edges) EXPECT_NE(e.face0, e.face1);
}

// A polyhedron without faces (Bullet leaves one so for degenerate points) has no features: it
// goes to Bullet's SAT, and building its (empty) columns must not read a face that is not there.
TEST(PolyhedronFeatures, AreNotClosedWithoutFaces) {
  btConvexPolyhedron empty;
  empty.m_vertices.push_back(btVector3(0, 0, 0));
  EXPECT_FALSE(FeaturesOf(empty).closed);
}

// A pad against hull pieces like the decomposition's (24 and 128 points), at random poses around
// each other: the test finds apart what Bullet's SAT finds apart, and otherwise an axis as shallow
// as Bullet's, but for pairs within a micrometre of touching.
TEST(FindPenetrationAxis, AgreesWithBulletsSat) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const auto box = Pad();
  for (const int points : {24, 128}) {
    const auto hull = RandomHull(rng, points, btVector3(0.015f, 0.01f, 0.004f));
    const btConvexPolyhedron& pb = *box->getConvexPolyhedron();
    const btConvexPolyhedron& ph = *hull->getConvexPolyhedron();
    const PolyhedronFeatures fb = FeaturesOf(pb), fh = FeaturesOf(ph);
    ASSERT_TRUE(fb.closed && fh.closed);
    int overlapping = 0, same_normal = 0;
    for (int trial = 0; trial < 10000; ++trial) {
      const btTransform X_WBox(RandomRotation(rng), btVector3(0, 0, 0));
      const btTransform X_WHull(RandomRotation(rng), btVector3(btScalar(0.03 * uniform(rng)),
                                                               btScalar(0.02 * uniform(rng)),
                                                               btScalar(0.012 * uniform(rng))));
      // Both orders: the box as A (a pad against the object) and as B.
      for (const bool box_first : {true, false}) {
        const btConvexPolyhedron& a = box_first ? pb : ph;
        const btConvexPolyhedron& b = box_first ? ph : pb;
        const btTransform& X_WA = box_first ? X_WBox : X_WHull;
        const btTransform& X_WB = box_first ? X_WHull : X_WBox;
        btVector3 bullet_axis;
        NoContacts contacts;
        const bool bullet_overlap = btPolyhedralContactClipping::findSeparatingAxis(
            a, b, X_WA, X_WB, bullet_axis, contacts);
        const auto axis = FindPenetrationAxis(box_first ? fb : fh, X_WA, box_first ? fh : fb, X_WB);
        if (bullet_overlap != axis.has_value()) {
          // Only a pair grazing on some axis may go either way.
          const btVector3 n = axis ? axis->normal_W : bullet_axis;
          EXPECT_LT(std::abs(DepthAlong(a, X_WA, b, X_WB, n)), 2e-6)
              << "trial " << trial << " points " << points;
          continue;
        }
        if (!axis) continue;
        ++overlapping;
        const double bullet_depth = DepthAlong(a, X_WA, b, X_WB, bullet_axis);
        EXPECT_NEAR(axis->depth_m, bullet_depth, 2e-6) << "trial " << trial << " points " << points;
        // The depth is along the returned axis, and the axis points from B towards A.
        EXPECT_NEAR(DepthAlong(a, X_WA, b, X_WB, axis->normal_W), axis->depth_m, 2e-6);
        const btVector3 centre_BA = X_WA * a.m_localCenter - X_WB * b.m_localCenter;
        if (centre_BA.dot(bullet_axis) > 0.2 * centre_BA.length()) {
          EXPECT_GT(axis->normal_W.dot(centre_BA), 0.0);
        }
        same_normal += axis->normal_W.dot(bullet_axis) > 0.9999f;
      }
    }
    EXPECT_GT(overlapping, 3000);  // the poses span both outcomes
    EXPECT_GT(same_normal, 0.98 * overlapping) << points << " points";
  }
}

// A pad wandering around a hull piece in small steps, as it does near the object each step: with
// the faces (or the edge pair) that last kept them apart tried first, the answer is exactly the one
// without them, and most apart poses are settled by those faces alone.
TEST(FindPenetrationAxis, AnswersTheSameWithTheLastSeparatingFaces) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> step(0.0, 1.0);
  const auto box = Pad();
  for (const int points : {24, 128}) {
    const auto hull = RandomHull(rng, points, btVector3(0.015f, 0.01f, 0.004f));
    const PolyhedronFeatures fb = FeaturesOf(*box->getConvexPolyhedron()),
                             fh = FeaturesOf(*hull->getConvexPolyhedron());
    for (const bool box_first : {true, false}) {
      btQuaternion R_WBox = RandomRotation(rng);
      const btVector3 away =
          btVector3(btScalar(step(rng)), btScalar(step(rng)), btScalar(step(rng))).normalized();
      const btTransform X_WHull = btTransform::getIdentity();
      SeparatingFaces last;
      int apart = 0, settled_by_last = 0, settled_by_edges = 0, touching = 0;
      for (int k = 0; k < 20000; ++k) {
        // In and out along one direction (0 to 40 mm from the hull's centre every 2,000 steps),
        // with 50 µm of jitter and a turn of 0.3° a step.
        const double reach_m = 0.02 * (1.0 - std::cos(2.0 * M_PI * k / 2000.0));
        const btVector3 jitter(btScalar(step(rng)), btScalar(step(rng)), btScalar(step(rng)));
        const btVector3 spin(btScalar(step(rng)), btScalar(step(rng)), btScalar(step(rng)));
        R_WBox = btQuaternion(spin.normalized(), btScalar(0.005)) * R_WBox;
        const btTransform X_WBox(R_WBox, away * btScalar(reach_m) + jitter * btScalar(5e-5));
        const PolyhedronFeatures& a = box_first ? fb : fh;
        const PolyhedronFeatures& b = box_first ? fh : fb;
        const btTransform& X_WA = box_first ? X_WBox : X_WHull;
        const btTransform& X_WB = box_first ? X_WHull : X_WBox;
        const SeparatingFaces before = last;
        const auto fresh = FindPenetrationAxis(a, X_WA, b, X_WB);
        const auto hinted = FindPenetrationAxis(a, X_WA, b, X_WB, &last);
        ASSERT_EQ(fresh.has_value(), hinted.has_value()) << "step " << k;
        if (!fresh) {
          ++apart;
          const bool settled = before.kind != SeparatingFaces::kNone && last.kind == before.kind &&
                               last.index == before.index && last.q_edge == before.q_edge;
          settled_by_last += settled;
          settled_by_edges += settled && before.kind == SeparatingFaces::kEdgePair;
          continue;
        }
        ++touching;
        EXPECT_EQ(last.kind, SeparatingFaces::kNone);
        EXPECT_EQ(fresh->depth_m, hinted->depth_m);
        EXPECT_EQ(fresh->normal_W, hinted->normal_W);
        EXPECT_EQ(fresh->edge_pair, hinted->edge_pair);
      }
      EXPECT_GT(touching, 1000) << points << " points";  // the walk spans both outcomes
      EXPECT_GT(apart, 1000) << points << " points";
      EXPECT_GT(settled_by_last, apart / 2) << points << " points";
      EXPECT_GT(settled_by_edges, 0) << points << " points";  // an edge pair's axis is a hint too
      EXPECT_GT(last.kept_by_motion, 0) << points << " points";  // and far away, the motion bound
    }
  }
}

// Two cubes' edges crossing at right angles, 1 mm into each other: the axis is the edge pair's,
// vertical, 1 mm deep, and B's nearest point is on its bottom edge.
TEST(FindPenetrationAxis, FindsAnEdgeEdgeAxis) {
  btBoxShape box(btVector3(0.01f, 0.01f, 0.01f));
  box.setMargin(0.0005f);
  box.initializePolyhedralFeatures();
  const btVector3 h = box.getHalfExtentsWithMargin();
  const btScalar r = h.x() * btSqrt(2.0f);  // a 45° edge's height above the centre
  const btTransform X_WA(btQuaternion(btVector3(1, 0, 0), btScalar(SIMD_PI / 4)),
                         btVector3(0, 0, 0));
  const btTransform X_WB(btQuaternion(btVector3(0, 1, 0), btScalar(SIMD_PI / 4)),
                         btVector3(0, 0, 2 * r - 0.001f));
  const PolyhedronFeatures f = FeaturesOf(*box.getConvexPolyhedron());
  const auto axis = FindPenetrationAxis(f, X_WA, f, X_WB);
  ASSERT_TRUE(axis.has_value());
  EXPECT_TRUE(axis->edge_pair);
  EXPECT_NEAR(axis->depth_m, 0.001, 1e-6);
  EXPECT_NEAR(axis->normal_W.z(), -1.0, 1e-6);  // A, below, moves down
  EXPECT_NEAR(axis->point_on_B_W.z(), r - 0.001, 1e-6);
  EXPECT_NEAR(axis->point_on_B_W.x(), 0.0, 1e-6);
  EXPECT_NEAR(axis->point_on_B_W.y(), 0.0, 1e-6);
  // Lifted 2 mm, the edge pair separates them, and no face normal does.
  const btTransform X_WB_high(X_WB.getRotation(), X_WB.getOrigin() + btVector3(0, 0, 0.002f));
  EXPECT_FALSE(FindPenetrationAxis(f, X_WA, f, X_WB_high).has_value());
}

// A pad resting flat on a hull's face, 0.2 mm in: the face's normal, not one of the coplanar
// edges'.
TEST(FindPenetrationAxis, PrefersTheFaceToCoplanarEdges) {
  const auto pad = Pad();
  btBoxShape slab(btVector3(0.05f, 0.05f, 0.01f));
  slab.setMargin(0.0005f);
  slab.initializePolyhedralFeatures();
  const btScalar top = slab.getHalfExtentsWithMargin().z(),
                 pad_half = pad->getHalfExtentsWithMargin().z();
  const btTransform X_WPad(btQuaternion(btVector3(0, 0, 1), 0.3f),
                           btVector3(0.004f, -0.003f, top + pad_half - 0.0002f));
  const auto axis =
      FindPenetrationAxis(FeaturesOf(*pad->getConvexPolyhedron()), X_WPad,
                          FeaturesOf(*slab.getConvexPolyhedron()), btTransform::getIdentity());
  ASSERT_TRUE(axis.has_value());
  EXPECT_FALSE(axis->edge_pair);
  EXPECT_NEAR(axis->depth_m, 0.0002, 1e-6);
  EXPECT_NEAR(axis->normal_W.z(), 1.0, 1e-6);
}

// A pad 1 mm above a slab: moved less than that gap since the axis was found, it is apart on the
// motion bound alone; tilted so that its corner comes down 1.2 mm, it touches, and the bound (the
// corner's travel exceeds the gap) leaves it to the test.
TEST(FindPenetrationAxis, KeepsAPairApartThatMovedLessThanItsGap) {
  const auto pad = Pad();
  btBoxShape slab(btVector3(0.05f, 0.05f, 0.01f));
  slab.setMargin(0.0005f);
  slab.initializePolyhedralFeatures();
  const PolyhedronFeatures fp = FeaturesOf(*pad->getConvexPolyhedron()),
                           fs = FeaturesOf(*slab.getConvexPolyhedron());
  const btScalar top = slab.getHalfExtentsWithMargin().z(),
                 pad_half = pad->getHalfExtentsWithMargin().z();
  const btTransform X_WSlab = btTransform::getIdentity();
  const btTransform X_WPad(btQuaternion::getIdentity(), btVector3(0, 0, top + pad_half + 0.001f));
  SeparatingFaces last;
  EXPECT_FALSE(FindPenetrationAxis(fp, X_WPad, fs, X_WSlab, &last).has_value());
  EXPECT_NEAR(last.gap_m, 0.001, 1e-6);
  EXPECT_EQ(last.kept_by_motion, 0);
  for (int k = 1; k <= 8; ++k) {  // 0.1 mm down a step: the gap still exceeds the travel
    const btTransform X_WPad_lower(X_WPad.getRotation(),
                                   X_WPad.getOrigin() - btVector3(0, 0, 0.0001f * k));
    EXPECT_FALSE(FindPenetrationAxis(fp, X_WPad_lower, fs, X_WSlab, &last).has_value());
  }
  EXPECT_EQ(last.kept_by_motion, 8);
  // Tilted about its short axis: the pad's end (22.5 mm out) comes down 1.2 mm into the slab.
  const btScalar tilt = btAsin(0.0012f / 0.0225f);
  const btTransform X_WPad_tilted(btQuaternion(btVector3(0, 1, 0), tilt), X_WPad.getOrigin());
  const auto axis = FindPenetrationAxis(fp, X_WPad_tilted, fs, X_WSlab, &last);
  ASSERT_TRUE(axis.has_value());
  EXPECT_EQ(last.kept_by_motion, 8);
  EXPECT_EQ(last.kind, SeparatingFaces::kNone);
  EXPECT_EQ(axis->depth_m, FindPenetrationAxis(fp, X_WPad_tilted, fs, X_WSlab)->depth_m);
}

// Every contact point the world has Bullet make, in order.
struct Collected : btDiscreteCollisionDetectorInterface::Result {
  std::vector<btVector3> points_on_B_W;
  void setShapeIdentifiersA(int, int) override {}
  void setShapeIdentifiersB(int, int) override {}
  void addContactPoint(const btVector3&, const btVector3& point_on_B_W, btScalar) override {
    points_on_B_W.push_back(point_on_B_W);
  }
};

// In a world, a pad pressed into a hull gets its contact points from Bullet's own separating axis
// test and clipping, as Bullet's convex-convex algorithm runs them: all of them where there are
// four or fewer, else the body pair's manifold keeps four (or three) of them.
TEST(BoxHullCollision, GivesBulletsContactPoints) {
  std::mt19937_64 rng(11);
  const auto hull = RandomHull(rng, 40, btVector3(0.02f, 0.02f, 0.01f));
  const auto pad = Pad();
  struct Found {
    std::vector<btVector3> clipped, manifold;  // Bullet's clipped points; the manifold's
  };
  const auto points = [&](bool ours, const btTransform& X_WPad) {
    btDefaultCollisionConfiguration configuration(BoxHullCollisionCreateFunc::ConstructionInfo());
    btCollisionDispatcher dispatcher(&configuration);
    BoxHullCollisionCreateFunc create;
    if (ours) {
      dispatcher.registerCollisionCreateFunc(BOX_SHAPE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE,
                                             &create);
      dispatcher.registerCollisionCreateFunc(CONVEX_HULL_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE,
                                             &create);
    }
    btDbvtBroadphase broadphase;
    btCollisionWorld world(&dispatcher, &broadphase, &configuration);
    world.getDispatchInfo().m_enableSatConvex = true;
    btCollisionObject pad_object, hull_object;
    pad_object.setCollisionFlags(
        0);  // a moving body: the default, static, never meets another static one
    pad_object.setCollisionShape(pad.get());
    pad_object.setWorldTransform(X_WPad);
    hull_object.setCollisionShape(hull.get());
    world.addCollisionObject(&pad_object);
    world.addCollisionObject(&hull_object);
    world.performDiscreteCollisionDetection();
    create.body_pairs().Commit(dispatcher);
    Found found;
    for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
      const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
      for (int i = 0; i < manifold->getNumContacts(); ++i)
        found.manifold.push_back(manifold->getContactPoint(i).getPositionWorldOnB());
    }
    // Bullet's test and clipping on the same pair, within the breaking threshold of its manifold.
    btPersistentManifold* probe = dispatcher.getNewManifold(&pad_object, &hull_object);
    const btScalar threshold = probe->getContactBreakingThreshold();
    dispatcher.releaseManifold(probe);
    Collected bullet;
    btVector3 axis;
    if (btPolyhedralContactClipping::findSeparatingAxis(*pad->getConvexPolyhedron(),
                                                        *hull->getConvexPolyhedron(), X_WPad,
                                                        btTransform::getIdentity(), axis, bullet)) {
      btVertexArray in, out;
      btPolyhedralContactClipping::clipHullAgainstHull(
          axis, *pad->getConvexPolyhedron(), *hull->getConvexPolyhedron(), X_WPad,
          btTransform::getIdentity(), btScalar(-1e30f) - threshold, threshold, in, out, bullet);
    }
    found.clipped = bullet.points_on_B_W;
    world.removeCollisionObject(&pad_object);
    world.removeCollisionObject(&hull_object);
    create.body_pairs().Commit(dispatcher);  // the pair no longer met gives its manifold back
    return found;
  };
  int compared = 0, reduced = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // The pad's face down on the hull's top, tilted a little, up to 1 mm in.
    btVector3 lo, hi;
    hull->getAabb(btTransform::getIdentity(), lo, hi);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    const btQuaternion tilt(
        btVector3(btScalar(uniform(rng)), btScalar(uniform(rng)), 0).normalized(),
        btScalar(0.2 * uniform(rng)));
    const btTransform X_WPad(tilt * btQuaternion(btVector3(0, 0, 1), btScalar(3 * uniform(rng))),
                             btVector3(btScalar(0.01 * uniform(rng)), btScalar(0.01 * uniform(rng)),
                                       hi.z() - 0.0005f + btScalar(0.002 * uniform(rng))));
    const Found bullet = points(false, X_WPad), ours = points(true, X_WPad);
    if (bullet.manifold.empty()) {
      EXPECT_TRUE(ours.manifold.empty()) << "trial " << trial;
      continue;
    }
    ++compared;
    if (bullet.clipped.size() <=
        4) {  // Bullet's manifold holds them all, merging near ones as ours does
      ASSERT_EQ(ours.manifold.size(), bullet.manifold.size()) << "trial " << trial;
      for (std::size_t i = 0; i < bullet.manifold.size(); ++i) {
        EXPECT_LT(ours.manifold[i].distance(bullet.manifold[i]), 1e-5)
            << "trial " << trial << " point " << i;
      }
    } else {
      ++reduced;
      EXPECT_GE(ours.manifold.size(), 3u) << "trial " << trial;
      EXPECT_LE(ours.manifold.size(), 4u) << "trial " << trial;
    }
    for (const btVector3& p : ours.manifold) {  // each of them one of Bullet's clipped points
      double nearest = 1e30;
      for (const btVector3& q : bullet.clipped) nearest = std::min(nearest, double(p.distance(q)));
      EXPECT_LT(nearest, 1e-5) << "trial " << trial;
    }
  }
  EXPECT_GT(reduced, 10);
  EXPECT_GT(compared, 100);
}

// A flat piece (points in one plane) has faces turned back on each other and edges without a
// plane on the Gauss map: no features, Bullet decides; a pad pressed on it still gets contacts.
TEST(BoxHullCollision, LeavesAFlatPieceToBullet) {
  btConvexHullShape flat;
  for (const btVector3& v :
       {btVector3(-0.01f, -0.01f, 0), btVector3(0.01f, -0.01f, 0), btVector3(0.01f, 0.01f, 0),
        btVector3(-0.01f, 0.01f, 0), btVector3(0, 0.012f, 0)}) {
    flat.addPoint(v, false);
  }
  flat.setMargin(0.0005f);
  flat.recalcLocalAabb();
  flat.initializePolyhedralFeatures();
  ASSERT_NE(flat.getConvexPolyhedron(), nullptr);
  EXPECT_FALSE(FeaturesOf(*flat.getConvexPolyhedron()).closed);
  BoxHullCollisionCreateFunc create;
  EXPECT_EQ(create.Features(flat), nullptr);
}

// A scaled shape, whose polyhedron is not where the shape is, has no features: Bullet decides.
TEST(BoxHullCollision, LeavesScaledShapesToBullet) {
  BoxHullCollisionCreateFunc create;
  btBoxShape box(btVector3(0.01f, 0.01f, 0.01f));
  box.initializePolyhedralFeatures();
  EXPECT_NE(create.Features(box), nullptr);
  box.setLocalScaling(btVector3(2, 2, 2));
  EXPECT_EQ(create.Features(box), nullptr);
  btBoxShape plain(btVector3(0.01f, 0.01f, 0.01f));  // no polyhedral features
  EXPECT_EQ(create.Features(plain), nullptr);
}

}  // namespace
}  // namespace ihm::sim
