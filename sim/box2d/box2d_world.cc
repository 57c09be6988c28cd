#include "sim/box2d/box2d_world.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <initializer_list>  // Box2D 2.4.1's headers use it without including it
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <box2d/box2d.h>

#include "core/check.h"
#include "fixtures/fixture_shape.h"
#include "sim/hand_limiter.h"
#include "sim/planar_geometry.h"

namespace ihm::sim {
namespace {

// Solids that overlap by less than this along the plane's normal pass beside each other.
constexpr double kDepthOverlap_m = 0.001;
// The fingers' travel: closing under the grip force, opening under the drive's spring (the
// Bullet hand's 0.3 kg fingers cover 2 mm in about 8 and 16 ms).
constexpr double kCloseSpeed_m_s = 0.5;
constexpr double kOpenSpeed_m_s = 0.12;
// A hand grips in the plane while its closing axis is within this of the plane's normal.
constexpr double kPadAxisTolerance_rad = 5.0 * kDeg;
// A hand's shapes are rebuilt when its attitude or its opening changes by more than this.
constexpr double kRebuild_m = 0.0005;
constexpr double kRebuild_rad = 0.5 * kDeg;
// A pad's grip is re-anchored when the object has slid this far under it.
constexpr double kReanchor_m = 0.0002;
// How much wider than the pads' opening an object may be and still push them apart.
constexpr double kWedge_m = 0.003;
// Points of a polygon closer than this are one (Box2D welds at a quarter of its skin).
constexpr double kWeld_m = 0.0001;

// What each Box2D fixture is: whose (an index into the world's names) and its depth.
struct FixtureTag {
  int name = 0;  // 0 is the object
  DepthRange depth;
  bool holds =
      false;  // a finger whose pads have the object between them: they touch it by the grip only
};

FixtureTag* TagOf(const b2Fixture* fixture) {
  return reinterpret_cast<FixtureTag*>(const_cast<b2Fixture*>(fixture)->GetUserData().pointer);
}

// Solids collide in the plane only where they also overlap along its normal: a finger beside the
// object, or a wall behind it, passes. A finger with the object between its pads touches it with
// its pad only, which the grip models (a hull's depth is its whole extent, wider than the object
// under the pad).
class DepthFilter final : public b2ContactFilter {
 public:
  bool ShouldCollide(b2Fixture* a, b2Fixture* b) override {
    const FixtureTag* ta = TagOf(a);
    const FixtureTag* tb = TagOf(b);
    if ((ta->holds && tb->name == 0) || (tb->holds && ta->name == 0)) return false;
    return b2ContactFilter::ShouldCollide(a, b) && ta->depth.Overlaps(tb->depth, kDepthOverlap_m);
  }
};

// Friction combined as Bullet combines it (the product), so both engines see the same μ.
class ContactRule final : public b2ContactListener {
 public:
  void PreSolve(b2Contact* contact, const b2Manifold*) override {
    contact->SetFriction(contact->GetFixtureA()->GetFriction() *
                         contact->GetFixtureB()->GetFriction());
    contact->SetRestitution(0.0f);
  }
};

double Wrap(double angle) { return std::remainder(angle, 2.0 * M_PI); }

Eigen::Vector2d ClampNorm(const Eigen::Vector2d& v, double limit) {
  const double n = v.norm();
  return n > limit ? v * (limit / n) : v;
}

// The object's convex pieces from its hulls (in a frame whose z is the plane's normal): each
// hull's shadow or section with its depth, merged where that bridges less than a millimetre and
// thinned where that cuts less than a third of one (the hulls themselves are within 1.5 mm of the
// scan): the spatula's 111 hulls leave 65 pieces.
std::vector<PlanarPiece> ObjectPieces(const std::vector<TriangleMesh>& hulls_A,
                                      PhysicsSettings::PlanarOutline outline) {
  constexpr double kMaxBridge_m = 0.001;
  constexpr double kMaxCut_m = 0.0003;
  std::vector<PlanarPiece> pieces;
  for (const auto& hull : hulls_A) {
    PlanarPiece piece;
    piece.outline = outline == PhysicsSettings::PlanarOutline::kSection ? SectionAtZ0(hull)
                                                                        : ShadowOfHull(hull);
    if (piece.outline.empty()) continue;
    piece.depth = {1e300, -1e300};
    for (const auto& v : hull.vertices) {
      piece.depth.low = std::min(piece.depth.low, v.z());
      piece.depth.high = std::max(piece.depth.high, v.z());
    }
    pieces.push_back(std::move(piece));
  }
  pieces = MergePieces(std::move(pieces), kMaxBridge_m);
  for (auto& piece : pieces) piece.outline = SimplifyConvex(std::move(piece.outline), kMaxCut_m);
  return pieces;
}

struct Hand {
  fixtures::GripperModel model;
  fixtures::ArmModel arm;
  std::string name;
  b2Body* body = nullptr;
  std::vector<b2Fixture*> parts;  // palm and fingers, as their shadows in the plane
  Pose attitude;                  // the hand's tilt and shift out of the plane
  Pose built_attitude;
  double built_width_m = -1.0;
  double width_m = 0.0;
  HandCommand command;
  std::optional<HandLimiter> limiter;
  LimitedCommand drive;  // this step's: what of the command the hardware carries out
  std::optional<PlanarPose> previous_target;
  Wrench wrench;
  // Both pads' hold on the object: they press at the same point of the plane, so one joint
  // carries the friction of the two (half the solver's work of a joint each).
  b2FrictionJoint* grip = nullptr;
  int name_index[3] = {0, 0, 0};  // palm, finger_left, finger_right
  // The last WidthOnObject: where the hand was on the object (its planar pose in the object's
  // setup frame, and its depth), and the width there.
  struct WidthCache {
    Pose X_P0H;
    double depth_m = 0.0;
    std::optional<double> width_m;
  };
  std::optional<WidthCache> width_cache;
  bool object_between = false;  // the object lies between the pads (they touch it by the grip only)
};

class Box2dWorld final : public World {
 public:
  Box2dWorld(const WorldSpec& spec, double units_per_metre)
      : spec_(spec), s_(units_per_metre), world_(b2Vec2(0.0f, 0.0f)) {
    IHM_DEMAND(!spec.hands.empty());
    const std::optional<Pose> plane =
        PadPlaneFrame(spec.hands[0].X_WH, spec.physics.gravity_W, 0.5 * kDeg);
    if (!plane) {
      throw std::invalid_argument(
          "the box2d world needs hand 0's closing axis horizontal, across a vertical plane");
    }
    X_WP_ = *plane;
    const Eigen::Vector3d g_P = X_WP_.rotation().inverse() * spec.physics.gravity_W;
    world_.SetGravity(b2Vec2(float(g_P.x() * s_), float(g_P.y() * s_)));
    world_.SetAllowSleeping(false);
    world_.SetContactFilter(&filter_);
    world_.SetContactListener(&rule_);
    names_.push_back("object");
    BuildObject();
    for (std::size_t k = 0; k < spec.hands.size(); ++k) BuildHand(static_cast<int>(k));
    for (const auto& f : spec.fixtures) BuildFixture(f);
  }

  void Command(int hand, const HandCommand& command) override { hands_.at(hand).command = command; }

  void Step() override {
    if (divergence_) return;
    const double dt = spec_.physics.dt_s;
    // A non-finite command would reach Box2D's asserts: it ends the trial as a divergence.
    for (std::size_t k = 0; k < hands_.size(); ++k) {
      const HandCommand& c = hands_[k].command;
      if (!c.X_WH.translation().allFinite() || !c.X_WH.rotation().coeffs().allFinite() ||
          !std::isfinite(c.grip_force_n)) {
        divergence_ = "the simulation stopped at t = " + std::to_string(time_s_) + " s: hand " +
                      std::to_string(k) + " was commanded a non-finite pose or force";
        return;
      }
    }
    for (std::size_t k = 0; k < hands_.size(); ++k) {
      Hand& h = hands_[k];
      h.drive = h.limiter->Next(h.command, h.width_m, dt);
      const SplitPose target = SplitInPlane(X_WP_.inverse() * h.drive.X_WH);
      // Hand 0 defines the plane: the part of its commands that would leave it is dropped.
      if (k > 0) h.attitude = target.attitude;
      // Where the pads would meet the object, for a hand that can pinch in the plane.
      const std::optional<double> width_on_object =
          GripsAlongNormal(h) ? WidthOnObject(h) : std::nullopt;
      MoveFingers(h, width_on_object);
      if (NeedsRebuild(h)) BuildHandParts(h);
      SetObjectBetween(h, Between(h, width_on_object));
      UpdateGrip(h, width_on_object);
      DriveWrist(h, target.planar, dt);
    }
    world_.Step(float(dt), std::max(8, spec_.physics.solver_iterations), 10);
    time_s_ += dt;
    CheckDivergence();
  }

  double time_s() const override { return time_s_; }
  std::optional<std::string> divergence() const override { return divergence_; }
  int hand_count() const override { return static_cast<int>(hands_.size()); }
  Wrench wrist_wrench(int hand) const override { return hands_.at(hand).wrench; }
  double finger_width_m(int hand) const override { return hands_.at(hand).width_m; }
  double grip_force_n(int hand) const override {
    const Hand& h = hands_.at(hand);
    return h.limiter->GripForce(h.command.grip_force_n);
  }

  Pose object_pose() const override { return X_WP_ * PlanarOf(object_).ToPose() * X_PO0_; }

  Pose hand_pose(int hand) const override {
    const Hand& h = hands_.at(hand);
    return X_WP_ * PlanarOf(h.body).ToPose() * h.attitude;
  }

  void TeleportObject(const Pose& X_WO) override {
    const PlanarPose p = SplitInPlane(X_WP_.inverse() * X_WO * X_PO0_.inverse()).planar;
    object_->SetTransform(b2Vec2(float(p.x * s_), float(p.y * s_)), float(p.theta));
    object_->SetLinearVelocity(b2Vec2(0, 0));
    object_->SetAngularVelocity(0);
    for (Hand& h : hands_) ReleaseGrip(h);
  }

  std::vector<LogContact> object_contacts() const override {
    std::vector<LogContact> out;
    for (const b2ContactEdge* e = object_->GetContactList(); e; e = e->next) {
      const b2Contact* c = e->contact;
      if (!c->IsTouching() || !c->IsEnabled()) continue;
      b2WorldManifold manifold;
      c->GetWorldManifold(&manifold);
      for (int i = 0; i < c->GetManifold()->pointCount; ++i) {
        LogContact lc;
        lc.a = names_[TagOf(c->GetFixtureA())->name];
        lc.b = names_[TagOf(c->GetFixtureB())->name];
        const b2Vec2 p = manifold.points[i];
        lc.point_W = X_WP_ * Eigen::Vector3d(p.x / s_, p.y / s_, 0.0);
        // Box2D's normal points from A to B; the log's from b into a.
        lc.normal_W =
            X_WP_.rotation() * Eigen::Vector3d(-manifold.normal.x, -manifold.normal.y, 0.0);
        lc.normal_force_n = c->GetManifold()->points[i].normalImpulse / s_ / spec_.physics.dt_s;
        out.push_back(lc);
      }
    }
    // The pads press along the plane's normal, where Box2D sees nothing: each holding pad is one
    // contact at its centre on the object's face.
    for (std::size_t k = 0; k < hands_.size(); ++k) {
      const Hand& h = hands_[k];
      if (!h.grip) continue;
      const Pose X_WH = hand_pose(static_cast<int>(k));
      for (int side = 0; side < 2; ++side) {
        const double sign = side == 0 ? -1.0 : 1.0;
        LogContact lc;
        lc.a = names_[h.name_index[1 + side]];
        lc.b = "object";
        lc.point_W = X_WH * Eigen::Vector3d(0.0, 0.0, sign * h.width_m / 2);
        lc.normal_W = X_WH.rotation() * Eigen::Vector3d(0.0, 0.0, -sign);
        lc.normal_force_n = grip_force_n(static_cast<int>(k));
        out.push_back(lc);
      }
    }
    return out;
  }

  std::vector<LogBody> bodies() const override { return WorldBodies(spec_); }

  std::map<std::string, Pose> body_poses() const override {
    std::map<std::string, Pose> out = {{"object", object_pose()}};
    for (std::size_t k = 0; k < hands_.size(); ++k) {
      const Hand& h = hands_[k];
      const Pose X_WH = hand_pose(static_cast<int>(k));
      out[h.name + "/palm"] = X_WH;
      out[h.name + "/finger_left"] = X_WH * X_HFinger(h.model, 0, h.width_m);
      out[h.name + "/finger_right"] = X_WH * X_HFinger(h.model, 1, h.width_m);
    }
    return out;
  }

  const std::vector<FixtureSpec>& fixtures() const override { return spec_.fixtures; }
  const Eigen::Vector3d& gravity_W() const override { return spec_.physics.gravity_W; }
  const fixtures::GripperModel& gripper(int hand) const override { return hands_.at(hand).model; }
  const fixtures::ArmModel& arm(int hand) const override { return hands_.at(hand).arm; }
  const std::vector<LogLimit>& limited(int hand) const override {
    return hands_.at(hand).limiter->limited();
  }

 private:
  PlanarPose PlanarOf(const b2Body* body) const {
    return {body->GetPosition().x / s_, body->GetPosition().y / s_, body->GetAngle()};
  }

  b2Vec2 ToB2(const Eigen::Vector2d& p_m) const {
    return b2Vec2(float(p_m.x() * s_), float(p_m.y() * s_));
  }

  // Adds `outline` (in the body's frame, m) as convex pieces Box2D can hold.
  void AddOutline(b2Body* body, std::vector<b2Fixture*>* into, const Polygon2& outline,
                  const FixtureTag& tag, double friction) {
    for (const Polygon2& piece : SplitConvex(outline, b2_maxPolygonVertices)) {
      Polygon2 welded;
      for (const auto& p : piece) {
        if (welded.empty() ||
            ((p - welded.back()).norm() > kWeld_m && (p - welded.front()).norm() > kWeld_m))
          welded.push_back(p);
      }
      // Box2D replaces a degenerate polygon by a unit box: slivers are left out instead.
      if (welded.size() < 3 || Area(welded) < 4 * kWeld_m * kWeld_m) continue;
      std::vector<b2Vec2> points;
      for (const auto& p : welded) points.push_back(ToB2(p));
      b2PolygonShape shape;
      shape.Set(points.data(), static_cast<int32>(points.size()));
      tags_.push_back(tag);
      b2FixtureDef def;
      def.shape = &shape;
      def.density = 0.0f;  // masses are set whole (SetMassData)
      def.friction = float(friction);
      def.userData.pointer = reinterpret_cast<uintptr_t>(&tags_.back());
      b2Fixture* fixture = body->CreateFixture(&def);
      if (into) into->push_back(fixture);
    }
  }

  void BuildObject() {
    const ObjectBodySpec& o = spec_.object;
    IHM_DEMAND(!o.hulls_O.empty());
    X_PO0_ = X_WP_.inverse() * o.X_WO;
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.bullet = true;  // tossed objects must not tunnel through thin fixtures
    object_ = world_.CreateBody(&def);
    // Pieces in the object's attitude to the plane, then placed in it.
    const SplitPose X_PO0 = SplitInPlane(X_PO0_);
    const Pose planar0 = X_PO0.planar.ToPose();
    std::vector<TriangleMesh> hulls_A;
    for (const auto& hull_O : o.hulls_O) hulls_A.push_back(Transformed(hull_O, X_PO0.attitude));
    const std::vector<PlanarPiece> pieces = ObjectPieces(hulls_A, spec_.physics.planar_outline);
    std::vector<TriangleMesh> hulls_P;
    for (const auto& hull_A : hulls_A) hulls_P.push_back(Transformed(hull_A, planar0));
    depth_field_.emplace(std::move(hulls_P));
    double area_m2 = 0.0;
    for (const PlanarPiece& piece : pieces) {
      Polygon2 outline;
      for (const auto& p : piece.outline)
        outline.push_back((planar0 * Eigen::Vector3d(p.x(), p.y(), 0.0)).head<2>());
      area_m2 += Area(outline);
      AddOutline(object_, nullptr, outline, {0, piece.depth}, o.friction);
    }
    if (object_->GetFixtureList() == nullptr) {
      throw std::invalid_argument("the object has no outline in hand 0's pad plane");
    }
    // Mass, centre and the inertia about the plane's normal, of the 3-D solid.
    Eigen::Vector3d com_P;
    double inertia_kg_m2;
    if (o.com_O && o.inertia_O) {
      com_P = X_PO0_ * *o.com_O;
      const Eigen::Vector3d n_O = X_PO0_.rotation().inverse() * Eigen::Vector3d::UnitZ();
      inertia_kg_m2 = n_O.dot(*o.inertia_O * n_O);
    } else {
      // The pieces as prisms: Box2D's own mass properties at the object's density per area.
      for (b2Fixture* f = object_->GetFixtureList(); f; f = f->GetNext())
        f->SetDensity(float(o.mass_kg / (area_m2 * s_ * s_)));
      object_->ResetMassData();
      com_P =
          Eigen::Vector3d(object_->GetLocalCenter().x / s_, object_->GetLocalCenter().y / s_, 0.0);
      inertia_kg_m2 = object_->GetInertia() / (s_ * s_) - o.mass_kg * com_P.head<2>().squaredNorm();
    }
    b2MassData mass;
    mass.mass = float(o.mass_kg);
    mass.center = ToB2(com_P.head<2>());
    mass.I = float((inertia_kg_m2 + o.mass_kg * com_P.head<2>().squaredNorm()) * s_ *
                   s_);  // about the body origin
    object_->SetMassData(&mass);
  }

  void BuildHand(int k) {
    const HandSpec& spec = spec_.hands[k];
    Hand h;
    h.model = spec.model;
    h.arm = spec.arm;
    h.name = HandName(k);
    h.command.X_WH = spec.X_WH;
    h.width_m = std::min(spec.initial_width_m, spec.model.max_width_m);
    h.limiter.emplace(k, spec.model, spec.arm, spec.X_WH, h.width_m);
    h.drive.X_WH = spec.X_WH;
    h.name_index[0] = AddName(h.name + "/palm");
    h.name_index[1] = AddName(h.name + "/finger_left");
    h.name_index[2] = AddName(h.name + "/finger_right");
    const SplitPose X_PH = SplitInPlane(X_WP_.inverse() * spec.X_WH);
    h.attitude = k == 0 ? Pose() : X_PH.attitude;
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.gravityScale = 0.0f;  // the arm carries its own weight
    def.position = ToB2({X_PH.planar.x, X_PH.planar.y});
    def.angle = float(X_PH.planar.theta);
    h.body = world_.CreateBody(&def);
    hands_.push_back(h);
    BuildHandParts(hands_.back());
  }

  int AddName(const std::string& name) {
    names_.push_back(name);
    return static_cast<int>(names_.size()) - 1;
  }

  bool GripsAlongNormal(const Hand& h) const {
    const Eigen::Vector3d z = h.attitude.rotation() * Eigen::Vector3d::UnitZ();
    return std::abs(z.z()) > std::cos(kPadAxisTolerance_rad);
  }

  bool NeedsRebuild(const Hand& h) const {
    return std::abs(h.width_m - h.built_width_m) > kRebuild_m ||
           (h.attitude.translation() - h.built_attitude.translation()).norm() > kRebuild_m ||
           h.attitude.rotation().angularDistance(h.built_attitude.rotation()) > kRebuild_rad;
  }

  // The palm and the fingers as their shadows in the plane, each as deep as it reaches.
  void BuildHandParts(Hand& h) {
    for (b2Fixture* f : h.parts) h.body->DestroyFixture(f);
    h.parts.clear();
    const auto& m = h.model;
    ShapePart palm;
    palm.box_size_m = m.palm_size_m;
    const PartShadow palm_shadow = ShadowOf(palm, h.attitude * fixtures::X_HPalm(m));
    AddOutline(h.body, &h.parts, palm_shadow.outline, {h.name_index[0], palm_shadow.depth},
               m.pad_friction);
    for (int side = 0; side < 2; ++side) {
      ShapePart finger;
      finger.box_size_m = fixtures::FingerBoxSize(m);
      const PartShadow shadow = ShadowOf(finger, h.attitude * X_HFinger(m, side, h.width_m));
      AddOutline(h.body, &h.parts, shadow.outline,
                 {h.name_index[1 + side], shadow.depth, h.object_between}, m.pad_friction);
    }
    b2MassData mass;
    mass.mass = float(m.wrist_mass_kg + 2.0 * m.finger_mass_kg);
    mass.center = b2Vec2(0, 0);
    mass.I = float(m.wrist_inertia_kg_m2 * s_ * s_);
    h.body->SetMassData(&mass);
    h.built_width_m = h.width_m;
    h.built_attitude = h.attitude;
  }

  // Where the pads would stop on the object: twice its furthest reach from the hand's mid-plane
  // (at the hand's depth) under the pad, sampled at its centre and towards its corners; empty
  // when the pad is off it.
  // Cached while the hand has not moved on the object (a held object, most steps).
  std::optional<double> WidthOnObject(Hand& h) const {
    const PlanarPose hand = PlanarOf(h.body);
    const PlanarPose object = PlanarOf(object_);
    const Pose X_P0P = object.ToPose().inverse();  // the object's pose at setup, from its pose now
    const Pose X_P0H = X_P0P * hand.ToPose();
    const double mid_depth = h.attitude.translation().z();
    // 10 µm or 10⁻⁵ of a turn off changes the width by less than the hulls' own error.
    if (h.width_cache && h.width_cache->X_P0H.IsApprox(X_P0H, 1e-5) &&
        std::abs(h.width_cache->depth_m - mid_depth) < 1e-6) {
      return h.width_cache->width_m;
    }
    std::optional<double> width;
    const Eigen::Vector2d half(0.4 * h.model.pad_size_m.x(), 0.4 * h.model.pad_size_m.y());
    for (const Eigen::Vector2d& offset :
         {Eigen::Vector2d(0, 0), Eigen::Vector2d(half.x(), half.y()),
          Eigen::Vector2d(-half.x(), half.y()), Eigen::Vector2d(half.x(), -half.y()),
          Eigen::Vector2d(-half.x(), -half.y())}) {
      const Eigen::Vector3d p_P = hand.ToPose() * Eigen::Vector3d(offset.x(), offset.y(), 0.0);
      const Eigen::Vector3d p_P0 = X_P0P * p_P;
      if (const auto depth = depth_field_->At(p_P0.head<2>())) {
        width = std::max(width.value_or(0.0), 2.0 * std::max(std::abs(depth->low - mid_depth),
                                                             std::abs(depth->high - mid_depth)));
      }
    }
    h.width_cache = Hand::WidthCache{X_P0H, mid_depth, width};
    return width;
  }

  // The fingers as their forces move them, no farther than the finger drive has got.
  void MoveFingers(Hand& h, const std::optional<double>& width_on_object) {
    MoveFingersFreely(h, width_on_object);
    if (h.drive.min_width_m) h.width_m = std::max(h.width_m, *h.drive.min_width_m);
    if (h.drive.max_width_m) h.width_m = std::min(h.width_m, *h.drive.max_width_m);
  }

  // Open: the fingers spread to the full stroke. Closed: they close until the pads meet the
  // object, if it lies between them, or each other.
  void MoveFingersFreely(Hand& h, const std::optional<double>& width_on_object) {
    const double dt = spec_.physics.dt_s;
    if (h.drive.grip_force_n <= 0.0) {
      h.width_m = std::min(h.model.max_width_m, h.width_m + kOpenSpeed_m_s * dt);
      return;
    }
    if (!GripsAlongNormal(h)) {
      // A hand closing across the plane pinches nothing in this model: it closes freely, and
      // holds its opening once the object comes between its fingers.
      if (!ObjectInGap(h)) h.width_m = std::max(0.0, h.width_m - kCloseSpeed_m_s * dt);
      return;
    }
    if (!Between(h, width_on_object)) {
      h.width_m = std::max(0.0, h.width_m - kCloseSpeed_m_s * dt);
    } else if (h.grip || h.width_m - *width_on_object <= kCloseSpeed_m_s * dt) {
      h.width_m =
          *width_on_object;  // pressing pads stay on the faces as the object slides under them
    } else {
      h.width_m -= kCloseSpeed_m_s * dt;
    }
  }

  // Whether the object overlaps the space between a hand's fingers, in the plane and in depth.
  bool ObjectInGap(const Hand& h) const {
    ShapePart gap;
    gap.box_size_m = {h.model.finger_length_m, h.model.pad_size_m.y(), std::max(h.width_m, 1e-4)};
    const PartShadow shadow = ShadowOf(
        gap, h.attitude * Pose::FromTranslation({fixtures::FingerCentreX(h.model), 0.0, 0.0}));
    if (shadow.outline.size() < 3 || shadow.outline.size() > b2_maxPolygonVertices) return false;
    std::vector<b2Vec2> points;
    for (const auto& p : shadow.outline) points.push_back(ToB2(p));
    b2PolygonShape shape;
    shape.Set(points.data(), static_cast<int32>(points.size()));
    for (const b2Fixture* f = object_->GetFixtureList(); f; f = f->GetNext()) {
      if (!TagOf(f)->depth.Overlaps(shadow.depth, 0.0)) continue;
      if (b2TestOverlap(f->GetShape(), 0, &shape, 0, object_->GetTransform(),
                        h.body->GetTransform()))
        return true;
    }
    return false;
  }

  // The object lies between the pads, not across one of them (a hull reaching past a pad is
  // beside the hand in 3-D, as when the second hand's fingertips carry the object). An object a
  // little wider than the opening (turned in the grip) wedges the pads apart.
  static bool Between(const Hand& h, const std::optional<double>& width_on_object) {
    return width_on_object && *width_on_object <= h.width_m + kWedge_m;
  }

  void SetObjectBetween(Hand& h, bool between) {
    if (between == h.object_between) return;
    h.object_between = between;
    for (b2Fixture* part : h.parts) {
      if (TagOf(part)->name == h.name_index[0]) continue;  // the palm
      TagOf(part)->holds = between;
      part->Refilter();
    }
  }

  void ReleaseGrip(Hand& h) {
    if (h.grip) world_.DestroyJoint(h.grip);
    h.grip = nullptr;
  }

  // Closed pads hold the object by friction: a friction joint at the pads' centre, its force
  // limited to 2·μ·F (two pads) and its torque to that times the pad patch's mean radius.
  void UpdateGrip(Hand& h, const std::optional<double>& on_object) {
    const double force = std::clamp(h.drive.grip_force_n, 0.0, h.model.max_force_n);
    const bool holding = Between(h, on_object) && h.width_m <= *on_object + 1e-6;
    if (!holding) return ReleaseGrip(h);
    const double mu = h.model.pad_friction * spec_.object.friction;
    const double patch_radius_m =
        2.0 / 3.0 * std::sqrt(h.model.pad_size_m.x() * h.model.pad_size_m.y() / M_PI);
    const b2Vec2 anchor = h.body->GetPosition();
    if (h.grip && b2Distance(h.grip->GetAnchorB(), anchor) > kReanchor_m * s_) ReleaseGrip(h);
    if (!h.grip) {
      b2FrictionJointDef def;
      def.Initialize(h.body, object_, anchor);
      def.collideConnected = true;  // the palm still meets the object
      h.grip = static_cast<b2FrictionJoint*>(world_.CreateJoint(&def));
    }
    h.grip->SetMaxForce(float(2.0 * mu * force * s_));
    h.grip->SetMaxTorque(float(2.0 * mu * force * patch_radius_m * s_ * s_));
  }

  // The wrist, as in the Bullet world: a critically damped PD on the hand's planar pose with the
  // command's velocity fed forward, its force and torque capped at the arm's limits.
  void DriveWrist(Hand& h, const PlanarPose& target, double dt) {
    const PlanarPose previous = h.previous_target.value_or(target);
    h.previous_target = target;
    const fixtures::GripperModel& m = h.model;
    const double wn = std::min(2.0 * M_PI * m.wrist_bandwidth_hz, 0.3 / dt);
    const double mass = m.wrist_mass_kg + 2.0 * m.finger_mass_kg;
    const PlanarPose now = PlanarOf(h.body);
    const Eigen::Vector2d v(h.body->GetLinearVelocity().x / s_, h.body->GetLinearVelocity().y / s_);
    const Eigen::Vector2d v_target =
        Eigen::Vector2d(target.x - previous.x, target.y - previous.y) / dt;
    const Eigen::Vector2d force =
        ClampNorm(mass * wn * wn * Eigen::Vector2d(target.x - now.x, target.y - now.y) +
                      mass * 2.0 * wn * (v_target - v),
                  m.wrist_max_force_n);
    const double w_target = Wrap(target.theta - previous.theta) / dt;
    const double torque =
        std::clamp(m.wrist_inertia_kg_m2 * wn * wn * Wrap(target.theta - now.theta) +
                       m.wrist_inertia_kg_m2 * 2.0 * wn * (w_target - h.body->GetAngularVelocity()),
                   -m.wrist_max_torque_nm, m.wrist_max_torque_nm);
    h.body->ApplyForceToCenter(ToB2(force), true);
    h.body->ApplyTorque(float(torque * s_ * s_), true);
    h.wrench.force_W = X_WP_.rotation() * Eigen::Vector3d(force.x(), force.y(), 0.0);
    h.wrench.torque_W = X_WP_.rotation() * Eigen::Vector3d(0.0, 0.0, torque);
  }

  void BuildFixture(const FixtureSpec& f) {
    b2BodyDef def;
    def.type = b2_staticBody;
    b2Body* body = world_.CreateBody(&def);
    const int name = AddName(f.name);
    for (const ShapePart& part : fixtures::FixtureShape(f)) {
      const PartShadow shadow = ShadowOf(part, X_WP_.inverse() * f.X_WF * part.X_BS);
      if (shadow.outline.empty()) continue;
      AddOutline(body, nullptr, shadow.outline, {name, shadow.depth}, f.friction);
    }
  }

  void CheckDivergence() {
    const PhysicsSettings& p = spec_.physics;
    auto fail = [&](const std::string& why) {
      divergence_ = "the simulation diverged at t = " + std::to_string(time_s_) + " s: " + why;
    };
    for (const b2Body* body = world_.GetBodyList(); body; body = body->GetNext()) {
      const b2Vec2 x = body->GetPosition();
      const b2Vec2 v = body->GetLinearVelocity();
      if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(body->GetAngle()) ||
          !std::isfinite(v.x) || !std::isfinite(v.y) || x.Length() / s_ > 1000.0) {
        return fail((body == object_ ? std::string("object") : std::string("a body")) +
                    " left the finite world");
      }
    }
    for (const b2Contact* c = world_.GetContactList(); c; c = c->GetNext()) {
      if (!c->IsTouching()) continue;
      b2WorldManifold manifold;
      c->GetWorldManifold(&manifold);
      for (int i = 0; i < c->GetManifold()->pointCount; ++i) {
        const double depth = -manifold.separations[i] / s_;
        if (depth > p.max_penetration_m) {
          return fail(names_[TagOf(c->GetFixtureA())->name] + " penetrates " +
                      names_[TagOf(c->GetFixtureB())->name] + " by " +
                      std::to_string(depth * 1000) + " mm");
        }
      }
    }
    const double speed = object_->GetLinearVelocity().Length() / s_;
    const double spin = std::abs(object_->GetAngularVelocity());
    if (speed > p.max_speed_m_s)
      return fail("the object moves at " + std::to_string(speed) + " m/s");
    if (spin > p.max_spin_rad_s)
      return fail("the object spins at " + std::to_string(spin) + " rad/s");
    const double energy = 0.5 * object_->GetMass() * speed * speed +
                          0.5 * object_->GetInertia() / (s_ * s_) * spin * spin;
    if (energy - object_energy_j_ > p.max_energy_jump_j) {
      return fail("the object's kinetic energy jumped by " +
                  std::to_string(energy - object_energy_j_) + " J in one step");
    }
    object_energy_j_ = energy;
  }

  WorldSpec spec_;
  double s_;                               // Box2D units per metre
  Pose X_WP_;                              // the plane
  Pose X_PO0_;                             // the object at setup, in the plane frame
  std::optional<DepthField> depth_field_;  // the object's hulls at setup, in the plane frame
  DepthFilter filter_;
  ContactRule rule_;
  b2World world_;
  std::deque<FixtureTag> tags_;  // stable addresses for the fixtures' user data
  std::vector<std::string> names_;
  b2Body* object_ = nullptr;
  std::vector<Hand> hands_;
  double time_s_ = 0.0;
  double object_energy_j_ = 0.0;
  std::optional<std::string> divergence_;
};

}  // namespace

std::unique_ptr<World> MakeBox2dWorld(const WorldSpec& spec, double units_per_metre) {
  return std::make_unique<Box2dWorld>(spec, units_per_metre);
}

}  // namespace ihm::sim
