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

}  // namespace ihm::sim
