#include "sim/world.h"

#include "fixtures/fixture_shape.h"

namespace ihm::sim {

std::string HandName(int hand) { return "hand" + std::to_string(hand); }

Pose X_HFinger(const fixtures::GripperModel& model, int side, double width_m) {
  const double sign = side == 0 ? -1.0 : 1.0;
  return Pose::FromTranslation(
      {fixtures::FingerCentreX(model), 0, sign * (width_m / 2 + model.pad_size_m.z() / 2)});
}

std::vector<LogBody> WorldBodies(const WorldSpec& spec) {
  std::vector<LogBody> out = {{"object", BodyRole::kObject, -1, {}, {}}};
  for (std::size_t k = 0; k < spec.hands.size(); ++k) {
    const int hand = static_cast<int>(k);
    const auto& m = spec.hands[k].model;
    out.push_back({HandName(hand) + "/palm", BodyRole::kHand, hand, fixtures::PalmShape(m), {}});
    for (const char* finger : {"/finger_left", "/finger_right"}) {
      out.push_back({HandName(hand) + finger, BodyRole::kHand, hand, fixtures::FingerShape(m), {}});
    }
  }
  for (const auto& f : spec.fixtures) {
    out.push_back({f.name, f.type == "floor" ? BodyRole::kGround : BodyRole::kFixture, -1,
                   fixtures::FixtureShape(f), f.X_WF});
  }
  return out;
}

namespace {

// The body named `name` as WorldBodies names it, seen from the object; false for the object.
bool Classify(const std::string& name, const std::vector<FixtureSpec>& fixtures,
              ObjectTouch* touch) {
  if (name.rfind("hand", 0) == 0) {
    const std::size_t slash = name.find('/');
    if (slash == std::string::npos) return false;
    touch->role = BodyRole::kHand;
    touch->hand = std::stoi(name.substr(4, slash - 4));
    const std::string link = name.substr(slash + 1);
    touch->link = link == "finger_left"    ? HandLink::kFingerLeft
                  : link == "finger_right" ? HandLink::kFingerRight
                                           : HandLink::kPalm;
    return true;
  }
  for (std::size_t i = 0; i < fixtures.size(); ++i) {
    if (fixtures[i].name != name) continue;
    touch->role = fixtures[i].type == "floor" ? BodyRole::kGround : BodyRole::kFixture;
    touch->fixture = static_cast<int>(i);
    return true;
  }
  return false;
}

}  // namespace

std::vector<ObjectTouch> ObjectTouches(const WorldView& world) {
  std::vector<ObjectTouch> touches;
  for (const LogContact& c : world.object_contacts()) {
    const bool object_is_a = c.a == "object";
    ObjectTouch touch;
    if (!Classify(object_is_a ? c.b : c.a, world.fixtures(), &touch)) continue;
    touch.point_W = c.point_W;
    // The log's normal points from b into a.
    touch.normal_W = object_is_a ? c.normal_W : Eigen::Vector3d(-c.normal_W);
    touch.normal_force_n = c.normal_force_n;
    touches.push_back(touch);
  }
  return touches;
}

}  // namespace ihm::sim
