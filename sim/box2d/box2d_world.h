#pragma once
// The planar implementation of sim::World with Box2D 2.4.1 (Debian's build). The plane is hand
// 0's pad plane at setup (sim/planar_geometry.h): vertical, its normal the closing axis, so the
// object pivots about the grasp axis and slides along the pads in it, and gravity lies in it.
// docs/planar.md says what is modelled and how; Box2D types stay inside box2d_world.cc.
#include <memory>

#include "sim/world.h"

namespace ihm::sim {

// Box2D lengths per metre. Debian's Box2D fixes b2_lengthUnitsPerMeter at 1, which makes its
// contact skin 1 cm; at 100 units per metre the skin is 0.1 mm and a hand-sized object is 3 to
// 20 units across, where Box2D is tuned to work (tests/sim/box2d_world_test shows slip and
// penetration at this scale and at 1).
inline constexpr double kBox2dUnitsPerMetre = 100.0;

// Throws std::invalid_argument when hand 0's closing axis is not horizontal (the plane would not
// hold gravity): the trial protocol sets planar trials up so that it is (trial/protocol.h).
std::unique_ptr<World> MakeBox2dWorld(const WorldSpec& spec,
                                      double units_per_metre = kBox2dUnitsPerMetre);

}  // namespace ihm::sim
