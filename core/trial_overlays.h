#pragma once
// What a replay of a log shows that the log cannot say, found by the caller in the task and the
// rule checker's verdict: the contact regions, the desired hand pose, the violations. The video
// renderer (render/) and the browser viewer (view/) draw the same.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/log.h"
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

// A hand's look when the log gives no shape for its bodies (a real robot's log with only the
// palm's pose): parts in the hand frame H, and the fingers drawn from the logged width.
struct FallbackHand {
  std::vector<ShapePart> palm_H;
  Eigen::Vector3d finger_box_m{0.045, 0.012, 0.006};  // length, across, thickness (closing z)
  double finger_centre_x_m = -0.0125;                 // along H's x
};
// A body's shapes as a replay draws them: the object's first shape replaced by `object_mesh` at
// X_OM (the mesh file's frame M in the object frame O) when one is given, as the task's mesh is
// (its region faces name its triangles).
std::vector<ShapePart> ReplayShapes(const LogBody& body, const std::filesystem::path& object_mesh,
                                    const Pose& X_OM);
// A mesh part's file: a relative path is taken from the log's folder, as the rule checker takes it.
std::filesystem::path ReplayMeshFile(const ShapePart& part, const std::string& log_name);

}  // namespace ihm
