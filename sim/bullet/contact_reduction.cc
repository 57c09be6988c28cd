#include "sim/bullet/contact_reduction.h"

#include <algorithm>
#include <array>
#include <utility>

#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>

#include "core/check.h"

namespace ihm::sim {

namespace {

constexpr btScalar kHeldBonus =
    btScalar(1.05);  // on a held point's score (a squared distance or an area)
constexpr btScalar kMinArea_m2 =
    btScalar(1e-10);  // twice a triangle's area below which it is a line

// The manifold point Bullet would make of a candidate, for matching it against the held ones.
btManifoldPoint PointOf(const btPersistentManifold& manifold, const ContactCandidate& c) {
  const btVector3 point_on_A_W = c.point_on_B_W + c.normal_on_B_W * c.distance;
  return btManifoldPoint(manifold.getBody0()->getWorldTransform().invXform(point_on_A_W),
                         manifold.getBody1()->getWorldTransform().invXform(c.point_on_B_W),
                         c.normal_on_B_W, c.distance);
}

// Up to four of candidates[from] spanning them (see SpanningContacts).
std::vector<int> Span(const std::vector<ContactCandidate>& candidates,
                      const std::vector<int>& from) {
  const int n = static_cast<int>(from.size());
  if (n <= kContactsPerBodyPair) return from;
  btVector3 normal_sum(0, 0, 0), centroid(0, 0, 0);
  for (int i : from) {
    normal_sum += candidates[i].normal_on_B_W;
    centroid += candidates[i].point_on_B_W;
  }
  centroid /= btScalar(n);
  const btVector3 axis = normal_sum.length2() > SIMD_EPSILON
                             ? normal_sum.normalized()
                             : candidates[from.front()].normal_on_B_W;
  std::vector<btVector3> in_plane(n);  // across the mean normal, from the centroid
  for (int k = 0; k < n; ++k) {
    const btVector3 r = candidates[from[k]].point_on_B_W - centroid;
    in_plane[k] = r - axis * axis.dot(r);
  }
  auto argmax = [&](auto score) {  // the first of the best, a held point's score raised
    int best = 0;
    btScalar best_score = 0;
    for (int k = 0; k < n; ++k) {
      const btScalar s = score(k) * (candidates[from[k]].held ? kHeldBonus : btScalar(1));
      if (k == 0 || s > best_score) best = k, best_score = s;
    }
    return std::pair(best, best_score);
  };
  const int a = argmax([&](int k) { return in_plane[k].length2(); }).first;
  const int b = argmax([&](int k) { return (in_plane[k] - in_plane[a]).length2(); }).first;
  const btVector3 ab = in_plane[b] - in_plane[a];
  auto side = [&](int k) {
    return ab.cross(in_plane[k] - in_plane[a]).dot(axis);
  };  // twice the signed area
  const auto [c, c_area] = argmax([&](int k) { return side(k); });
  const auto [d, d_area] = argmax([&](int k) { return -side(k); });
  std::vector<int> chosen = {from[a]};
  if (b != a) chosen.push_back(from[b]);
  if (c_area > kMinArea_m2) chosen.push_back(from[c]);
  if (d_area > kMinArea_m2) chosen.push_back(from[d]);
  return chosen;
}

}  // namespace

std::vector<int> SpanningContacts(const std::vector<ContactCandidate>& candidates) {
  const int n = static_cast<int>(candidates.size());
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  if (n <= kContactsPerBodyPair) return all;
  std::vector<int> touching, apart;
  for (int i = 0; i < n; ++i) (candidates[i].distance <= 0 ? touching : apart).push_back(i);
  std::vector<int> chosen = Span(candidates, touching.empty() ? all : touching);
  // Room left: the points about to touch farthest from those chosen, so a turn meets them.
  while (chosen.size() < kContactsPerBodyPair && !touching.empty() && !apart.empty()) {
    auto nearest_chosen = [&](int i) {
      btScalar nearest = BT_LARGE_FLOAT;
      for (int j : chosen)
        nearest =
            std::min(nearest, candidates[i].point_on_B_W.distance2(candidates[j].point_on_B_W));
      return nearest * (candidates[i].held ? kHeldBonus : btScalar(1));
    };
    std::size_t best = 0;
    for (std::size_t k = 1; k < apart.size(); ++k) {
      if (nearest_chosen(apart[k]) > nearest_chosen(apart[best])) best = k;
    }
    if (nearest_chosen(apart[best]) <= kMinArea_m2) break;  // on a chosen point
    chosen.push_back(apart[best]);
    apart.erase(apart.begin() + static_cast<std::ptrdiff_t>(best));
  }
  return chosen;
}

BodyPairContacts::Pair* BodyPairContacts::Find(const btCollisionObject* a,
                                               const btCollisionObject* b) {
  for (Pair& pair : pairs_) {
    if ((pair.body0 == a && pair.body1 == b) || (pair.body0 == b && pair.body1 == a)) return &pair;
  }
  return nullptr;
}

const btPersistentManifold& BodyPairContacts::Manifold(btDispatcher& dispatcher,
                                                       const btCollisionObject* a,
                                                       const btCollisionObject* b) {
  Pair* pair = Find(a, b);
  if (pair == nullptr)
    pair = &pairs_.emplace_back(Pair{a, b, dispatcher.getNewManifold(a, b), {}, {}, false});
  pair->met = true;
  return *pair->manifold;
}

void BodyPairContacts::Add(const btCollisionObjectWrapper* a, const btCollisionObjectWrapper* b,
                           const btVector3& normal_on_B_W, const btVector3& point_on_B_W,
                           btScalar distance) {
  Pair* found = Find(a->getCollisionObject(), b->getCollisionObject());
  IHM_DEMAND(found != nullptr);  // Manifold() comes first
  Pair& pair = *found;
  ContactCandidate c;
  c.distance = distance;
  if (pair.body0 == a->getCollisionObject()) {
    c.normal_on_B_W = normal_on_B_W;
    c.point_on_B_W = point_on_B_W;
    c.index_a = a->m_index, c.index_b = b->m_index;
  } else {  // the other way round: B's point is A's, and the normal turns
    c.normal_on_B_W = -normal_on_B_W;
    c.point_on_B_W = point_on_B_W + normal_on_B_W * distance;
    c.index_a = b->m_index, c.index_b = a->m_index;
  }
  pair.candidates.push_back(c);
}

void BodyPairContacts::Commit(btDispatcher& dispatcher) {
  for (std::size_t i = 0; i < pairs_.size();) {
    Pair& pair = pairs_[i];
    CommitPair(pair);
    if (!pair.met && pair.manifold->getNumContacts() == 0) {
      dispatcher.releaseManifold(pair.manifold);
      pairs_.erase(pairs_.begin() + static_cast<std::ptrdiff_t>(i));
      continue;
    }
    pair.met = false;
    ++i;
  }
}

void BodyPairContacts::CommitPair(Pair& pair) {
  btPersistentManifold& manifold = *pair.manifold;
  const btCollisionObject* body0 = manifold.getBody0();
  const btCollisionObject* body1 = manifold.getBody1();
  // As Bullet's compound algorithm does before its pieces add points: the held points where the
  // bodies are now, those come apart gone.
  manifold.refreshContactPoints(body0->getWorldTransform(), body1->getWorldTransform());
  std::vector<ContactCandidate>& candidates = pair.candidates;
  if (candidates.empty()) return;  // apart: the held points stay until they break, as in Bullet
  const btScalar threshold = manifold.getContactBreakingThreshold();
  std::erase_if(candidates, [&](const ContactCandidate& c) {
    return c.distance > threshold;
  });  // as addContactPoint would

  // The held point each new one finds again (Bullet's match), and the held points not found
  // again, which compete as they are: a manifold gathers its patch over steps, as Bullet's does.
  const int held = manifold.getNumContacts();
  const int found = static_cast<int>(candidates.size());
  std::vector<int>& entry = pair.entry;
  entry.assign(found, -1);
  std::array<bool, kContactsPerBodyPair> found_again{};
  for (int i = 0; i < found; ++i) {
    entry[i] = manifold.getCacheEntry(PointOf(manifold, candidates[i]));
    candidates[i].held = entry[i] >= 0;
    if (entry[i] >= 0) found_again[entry[i]] = true;
  }
  for (int k = 0; k < held; ++k) {
    if (found_again[k]) continue;
    const btManifoldPoint& p = manifold.getContactPoint(k);
    candidates.push_back(
        {p.m_normalWorldOnB, p.m_positionWorldOnB, p.getDistance(), p.m_index0, p.m_index1, true});
    entry.push_back(k);
  }
  const std::vector<int> chosen = SpanningContacts(candidates);

  // The held points none of the chosen is go, last first (a removal moves the last point in);
  // then the chosen new points go in, each in place of the held point it finds again, if any.
  std::array<bool, kContactsPerBodyPair> stays{};
  for (int i : chosen) {
    if (entry[i] >= 0) stays[entry[i]] = true;
  }
  for (int k = held - 1; k >= 0; --k) {
    if (!stays[k]) manifold.removeContactPoint(k);
  }
  btCollisionObjectWrapper wrap0(nullptr, body0->getCollisionShape(), body0,
                                 body0->getWorldTransform(), -1, -1);
  btCollisionObjectWrapper wrap1(nullptr, body1->getCollisionShape(), body1,
                                 body1->getWorldTransform(), -1, -1);
  btManifoldResult result(&wrap0, &wrap1);
  result.setPersistentManifold(&manifold);
  for (int i : chosen) {
    if (i >= found) continue;  // a held point not found again stays as it is
    const ContactCandidate& c = candidates[i];
    result.setShapeIdentifiersA(-1, c.index_a);
    result.setShapeIdentifiersB(-1, c.index_b);
    result.addContactPoint(c.normal_on_B_W, c.point_on_B_W, c.distance);
  }
  manifold.refreshContactPoints(body0->getWorldTransform(), body1->getWorldTransform());
  candidates.clear();
}

void BodyPairContacts::Release(btDispatcher& dispatcher) {
  for (Pair& pair : pairs_) dispatcher.releaseManifold(pair.manifold);
  pairs_.clear();
}

}  // namespace ihm::sim
