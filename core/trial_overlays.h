#pragma once
// What a replay of a log shows that the log cannot say, found by the caller in the task and the
// rule checker's verdict: the contact regions, the desired hand pose, the violations. The video
// renderer (render/) and the browser viewer (view/) draw the same.
#include <optional>
#include <string>
#include <vector>

#include "core/pose.h"

namespace ihm {

struct TrialOverlays {
  std::vector<int> initial_region_faces;  // triangles of the object's mesh (the task's C_i)
  std::vector<int> desired_region_faces;  // the task's C_d
  std::optional<Pose> X_OH_desired;       // the task's H_d: a ghost of hand 0 placed there
  struct Violation {
    double t_start_s = 0.0;
    double t_end_s = 0.0;
    std::string label;  // e.g. "R-hold: the object slid 4 mm in the final hold"
  };
  std::vector<Violation> violations;
  std::string title;  // a line at the top, e.g. the task's name
};

}  // namespace ihm
