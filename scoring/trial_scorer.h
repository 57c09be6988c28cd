#pragma once
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/task.h"
#include "core/task_assets.h"
#include "core/trial.h"
#include "scoring/contact_error.h"
#include "scoring/object_model.h"
#include "scoring/pose_errors.h"

namespace ihm::scoring {

struct ScoreOptions {
  GeodesicMethod geodesic = GeodesicMethod::kHeat;
  double touch_tolerance_m = kTouchTolerance_m;
};

// Fills the setup errors, the 10 % rule's setup.discarded and the metrics of trial records (the
// outcome is the judge's: trial/judge.h). Objects are
// prepared once (ObjectModel) and desired regions once per task, then reused for every trial.
// Not thread-safe: one scorer per thread.
class TrialScorer {
 public:
  explicit TrialScorer(ScoreOptions options = {});

  // Scores `trial` against `task`. Paths in the trial (link meshes) resolve against
  // `trial_dir`. Metrics that cannot be computed are null with the reason in trial->notes.
  // Throws InputError for a missing link mesh and the like.
  void Score(const Task& task, TrialRecord* trial, const std::filesystem::path& trial_dir);

  // The prepared object of a task (built on first use).
  ObjectModel& Object(const Task& task);

 private:
  const PreparedRegion& Region(const Task& task, const GraspSpec& grasp, const char* end);

  ScoreOptions options_;
  MeshCache meshes_;
  std::map<std::string, std::unique_ptr<ObjectModel>> objects_;  // key: mesh path + X_MO
  std::map<std::string, PreparedRegion> regions_;                // key: task name + end
};

}  // namespace ihm::scoring
