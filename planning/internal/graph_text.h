#pragma once
// What the graph's build and its search share: finger 2's ray start and the millimetres in reasons.
#include <cstdio>
#include <string>

namespace ihm::planning::internal {

inline constexpr double kRayStart_m =
    0.0005;  // finger 2's ray starts this far inside, past the scan's own bumps

inline std::string Mm(double m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f mm", m * 1000.0);
  return text;
}

}  // namespace ihm::planning::internal
