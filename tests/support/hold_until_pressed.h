#pragma once
// A real finger drive takes tens of milliseconds to close on an object placed between the pads:
// as the trial runner's setup does, the test holds the object where it was placed (teleporting
// it back each step) until both of hand 0's pads press on it, at most max_s.
#include <string>

#include "sim/world.h"

namespace ihm::testing {

inline void HoldUntilPadsPress(sim::World& world, double dt_s, double max_s = 1.0) {
  const Pose X_WO_placed = world.object_pose();
  for (double t = 0.0; t < max_s; t += dt_s) {
    bool pressing[2] = {false, false};
    for (const LogContact& c : world.object_contacts()) {
      if (c.normal_force_n <= 0.0) continue;
      for (const std::string* link : {&c.a, &c.b}) {
        if (*link == "hand0/finger_left") pressing[0] = true;
        if (*link == "hand0/finger_right") pressing[1] = true;
      }
    }
    if (pressing[0] && pressing[1]) return;
    world.TeleportObject(X_WO_placed);
    world.Step();
  }
}

}  // namespace ihm::testing
