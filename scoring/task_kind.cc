#include "scoring/task_kind.h"

#include <cmath>

namespace ihm::scoring {

TaskKind KindOf(const Task& task) {
  if (task.name.rfind("paper/", 0) == 0) {
    return {std::string("paper Level ") + (task.level == 1   ? "I"
                                           : task.level == 2 ? "II"
                                                             : "III"),
            task.level};
  }
  if (task.level == 2) return {"to a region", 50000};  // Level II: the hand pose is free
  if (!task.initial.X_OH || !task.desired.X_OH) return {"regrasp", 100000};
  const Pose T = task.initial.X_OH->inverse() * *task.desired.X_OH;
  const Eigen::AngleAxisd turn(T.rotation());
  const double angle_deg = turn.angle() * 180.0 / M_PI;
  const int degrees = static_cast<int>(std::lround(angle_deg));
  const double off_axis_deg = std::acos(std::min(1.0, std::abs(turn.axis().z()))) * 180.0 / M_PI;
  const double moved_m = T.translation().norm();
  if (angle_deg >= 2.0 && off_axis_deg <= 5.0 && moved_m < 0.005)
    return {"pivot " + std::to_string(degrees) + "°", 1000 + degrees};
  if (angle_deg < 2.0 && moved_m >= 0.002) return {"slide", 10000};
  if (angle_deg >= 45.0) return {"flip " + std::to_string(degrees) + "°", 20000 + degrees};
  return {"regrasp", 100000};
}

}  // namespace ihm::scoring
