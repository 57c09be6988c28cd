#pragma once
// What `ihmbench render` and `ihmbench view` find for a log besides its steps: its task (the
// --task option, else the log's task_file, else a shipped task of its name), the task's contact
// regions as the object mesh's triangles and its H_d, and the violations `ihmbench check` finds.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/log.h"
#include "core/pose.h"
#include "core/task.h"
#include "core/trial_overlays.h"

namespace ihm::apps {

struct LogOverlays {
  TrialOverlays overlays;
  // The task's mesh, to draw in place of the logged one (its region faces name its triangles),
  // at X_OM (the mesh file's frame M in the object frame O); empty when the log's own is drawn.
  std::filesystem::path object_mesh;
  Pose X_OM;
  std::optional<Task> task;
};

bool IsFile(const std::filesystem::path& path);  // an existing regular file
// A path the log's header carries among its extra fields ("task_file", "scene_file"), or "".
std::string LogExtraPath(const LogHeader& header, const char* key);

// The YuMi's palm and fingers, for a hand whose log gives only the palm's pose.
FallbackHand YumiFallbackHand();

// The log read whole: its header, its steps, and a note on stderr when its last line is cut short.
struct ReadLogResult {
  LogHeader header;
  std::vector<LogStep> steps;
};
ReadLogResult ReadWholeLog(const std::string& log_file, const char* doing);

// Throws InputError naming --task when it names another task than the log's. Without a task it
// says on stderr that regions and the desired pose are not drawn.
LogOverlays OverlaysForLog(const LogHeader& header, const std::vector<LogStep>& steps,
                           const std::string& log_file, const std::string& task_option);

}  // namespace ihm::apps
