#include "sim/bullet/box_hull_prefilter.h"

#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btConvexConvexAlgorithm.h>
#include <BulletCollision/CollisionShapes/btConvexPolyhedron.h>

namespace ihm::sim {
namespace {

// A pair closer than this goes to Bullet's SAT whatever: far above single precision's rounding at
// the scale of a hand (1e-8 m), far below any gap that matters.
constexpr double kApartGap_m = 1e-5;

// Bullet's convex-convex algorithm behind the face-axis test. The manifold is this algorithm's (or
// the one it was given), created on the first call as Bullet's own algorithm creates it, so the
// world's manifolds come and go in the same order; Bullet's algorithm runs on it without owning it.
class BoxHullPrefilterAlgorithm final : public btActivatingCollisionAlgorithm {
 public:
  BoxHullPrefilterAlgorithm(const btCollisionAlgorithmConstructionInfo& info, const btCollisionObjectWrapper* body0,
                            const btCollisionObjectWrapper* body1, btConvexPenetrationDepthSolver* depth_solver)
      : btActivatingCollisionAlgorithm(info, body0, body1), manifold_(info.m_manifold), depth_solver_(depth_solver) {}

  ~BoxHullPrefilterAlgorithm() override {
    delete bullet_;
    if (own_manifold_ && manifold_ != nullptr) m_dispatcher->releaseManifold(manifold_);
  }

  void processCollision(const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1, const btDispatcherInfo& dispatch_info,
                        btManifoldResult* result) override {
    if (manifold_ == nullptr) {
      manifold_ = m_dispatcher->getNewManifold(body0->getCollisionObject(), body1->getCollisionObject());
      own_manifold_ = true;
    }
    result->setPersistentManifold(manifold_);
    const bool box_first = body0->getCollisionShape()->getShapeType() == BOX_SHAPE_PROXYTYPE;
    const btCollisionObjectWrapper* box = box_first ? body0 : body1;
    const btCollisionObjectWrapper* hull = box_first ? body1 : body0;
    const bool apart = BoxApartFromHull(*static_cast<const btBoxShape*>(box->getCollisionShape()), box->getWorldTransform(),
                                        *static_cast<const btConvexHullShape*>(hull->getCollisionShape()), hull->getWorldTransform(),
                                        kApartGap_m);
    if (!apart) Bullet(body0, body1).processCollision(body0, body1, dispatch_info, result);
    if (own_manifold_) result->refreshContactPoints();
  }

  btScalar calculateTimeOfImpact(btCollisionObject* body0, btCollisionObject* body1, const btDispatcherInfo& dispatch_info,
                                 btManifoldResult* result) override {
    return bullet_ != nullptr ? bullet_->calculateTimeOfImpact(body0, body1, dispatch_info, result) : btScalar(1);
  }

  void getAllContactManifolds(btManifoldArray& manifolds) override {
    if (manifold_ != nullptr && own_manifold_) manifolds.push_back(manifold_);
  }

 private:
  btConvexConvexAlgorithm& Bullet(const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1) {
    if (bullet_ == nullptr) {
      btCollisionAlgorithmConstructionInfo info(m_dispatcher, 0);
      info.m_manifold = manifold_;
      bullet_ = new btConvexConvexAlgorithm(manifold_, info, body0, body1, depth_solver_, 0, 3);  // Bullet's defaults
    }
    return *bullet_;
  }

  btPersistentManifold* manifold_;
  bool own_manifold_ = false;
  btConvexPenetrationDepthSolver* depth_solver_;
  btConvexConvexAlgorithm* bullet_ = nullptr;
};

}  // namespace

bool BoxApartFromHull(const btBoxShape& box, const btTransform& X_WBox, const btConvexHullShape& hull, const btTransform& X_WHull,
                      double gap_m) {
  const btConvexPolyhedron* polyhedron = hull.getConvexPolyhedron();
  // Bullet decides for a hull without polyhedral features, or a scaled shape (whose polyhedron's
  // vertices may not be where the shape is); the world builds neither.
  const btVector3 unit(1, 1, 1);
  if (polyhedron == nullptr || hull.getLocalScaling() != unit || box.getLocalScaling() != unit) return false;
  // The box as its polyhedron has it: vertices at the half extents with the margin.
  const btVector3 a = box.getHalfExtentsWithMargin();
  const btScalar gap = btScalar(gap_m);
  // The box's face axes: the hull's vertices, in the box's frame, all beyond one face.
  const btTransform X_BoxHull = X_WBox.inverseTimes(X_WHull);
  btVector3 lo(BT_LARGE_FLOAT, BT_LARGE_FLOAT, BT_LARGE_FLOAT), hi = -lo;
  for (int i = 0; i < polyhedron->m_vertices.size(); ++i) {
    const btVector3 v = X_BoxHull * polyhedron->m_vertices[i];
    lo.setMin(v);
    hi.setMax(v);
  }
  for (int k = 0; k < 3; ++k) {
    if (lo[k] > a[k] + gap || hi[k] < -a[k] - gap) return true;
  }
  // The hull's face normals: the whole box in front of one face's plane. (Behind the hull along a
  // face normal is in front of another face, for a closed hull.)
  const btTransform X_HullBox = X_BoxHull.inverse();
  const btVector3& centre = X_HullBox.getOrigin();
  const btMatrix3x3& R_HullBox = X_HullBox.getBasis();
  for (int f = 0; f < polyhedron->m_faces.size(); ++f) {
    const btScalar* plane = polyhedron->m_faces[f].m_plane;  // n·x + d = 0, n outward
    const btVector3 n(plane[0], plane[1], plane[2]);
    const btVector3 n_Box = R_HullBox.transpose() * n;
    const btScalar nearest = n.dot(centre) + plane[3] - (a.x() * btFabs(n_Box.x()) + a.y() * btFabs(n_Box.y()) + a.z() * btFabs(n_Box.z()));
    if (nearest > gap) return true;
  }
  return false;
}

btCollisionAlgorithm* BoxHullPrefilterCreateFunc::CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& info,
                                                                           const btCollisionObjectWrapper* body0,
                                                                           const btCollisionObjectWrapper* body1) {
  // The dispatcher's pool holds algorithms the size of Bullet's convex-convex one.
  static_assert(sizeof(BoxHullPrefilterAlgorithm) <= sizeof(btConvexConvexAlgorithm));
  void* memory = info.m_dispatcher1->allocateCollisionAlgorithm(sizeof(BoxHullPrefilterAlgorithm));
  return new (memory) BoxHullPrefilterAlgorithm(info, body0, body1, &depth_solver_);
}

}  // namespace ihm::sim
