#include "scoring/trial_scorer.h"

#include <sstream>

namespace ihm::scoring {
namespace {

std::string ObjectKey(const Task& task) {
  std::ostringstream key;
  key.precision(17);
  key << task.mesh_path().string();
  for (double x : task.object.X_MO.translation()) key << ' ' << x;
  for (double x : task.object.X_MO.quat_wxyz()) key << ' ' << x;
  return key.str();
}

void SetOrNote(std::optional<double>* slot, const std::optional<double>& value,
               const std::string& reason, const std::string& field, TrialRecord* trial) {
  *slot = value;
  if (value) {
    trial->notes.erase(field);
  } else {
    trial->notes[field] = reason;
  }
}

// A Level II trial's progress: 1 − G_euc(reached, C_d) / G_euc(setup, C_d); none when the setup
// already lay within kRegionProgressFloor_m of C_d (there was no way to go).
constexpr double kRegionProgressFloor_m = 0.001;
std::optional<double> RegionProgress(const std::optional<double>& setup_g_m,
                                     const std::optional<double>& reached_g_m) {
  if (!setup_g_m || !reached_g_m || *setup_g_m < kRegionProgressFloor_m) return std::nullopt;
  return 1.0 - *reached_g_m / *setup_g_m;
}

}  // namespace

TrialScorer::TrialScorer(ScoreOptions options) : options_(options) {}

ObjectModel& TrialScorer::Object(const Task& task) {
  const std::string key = ObjectKey(task);
  auto it = objects_.find(key);
  if (it == objects_.end()) {
    it = objects_
             .emplace(key, std::make_unique<ObjectModel>(*meshes_.Get(task.mesh_path()),
                                                         task.object.X_MO))
             .first;
  }
  return *it->second;
}

const PreparedRegion& TrialScorer::Region(const Task& task, const GraspSpec& grasp,
                                          const char* end) {
  const std::string key = task.file.string() + "|" + task.name + "|" + end;
  auto it = regions_.find(key);
  if (it == regions_.end()) {
    ObjectModel& object = Object(task);
    it = regions_
             .emplace(key, PrepareRegion(object, RegionVertices(object, task, grasp, meshes_,
                                                                options_.touch_tolerance_m)))
             .first;
  }
  return it->second;
}

void TrialScorer::Score(const Task& task, TrialRecord* trial,
                        const std::filesystem::path& trial_dir) {
  ObjectModel& object = Object(task);
  const bool region_level = task.level == 2 || task.level == 3;

  // Setup (paper Sec. II-B step 1): Ĥ_i against H_i, and the 10 % discard rule.
  if (trial->setup.X_OH && task.initial.X_OH) {
    const PoseError setup =
        SetupPoseError(*task.initial.X_OH, *trial->setup.X_OH, task.desired.X_OH);
    PoseErrors errors = trial->setup.errors.value_or(PoseErrors{});
    errors.err_pos_m = setup.err_pos_m;
    SetOrNote(&errors.err_pos_pct, setup.err_pos_pct, setup.err_pos_pct_reason, "setup.err_pos_pct",
              trial);
    errors.err_or_pct = setup.err_or_pct;
    trial->setup.errors = errors;
    trial->setup.discarded = SetupDiscarded(setup);
  }
  // A Level II task's progress is the region error's: how far the setup's contacts lay from C_d.
  std::optional<double> setup_g_desired_m;
  if (region_level && !trial->setup.contacts.empty() && task.initial.contact_region) {
    std::vector<std::string> untouched;
    const auto setup_vertices = ReachedVertices(object, trial->setup.contacts, trial_dir, meshes_,
                                                &untouched, options_.touch_tolerance_m);
    const ContactError e = ContactRegionError(object, Region(task, task.initial, "initial"),
                                              setup_vertices, options_.geodesic);
    PoseErrors errors = trial->setup.errors.value_or(PoseErrors{});
    SetOrNote(&errors.g_euc_m, e.g_euc_m, e.g_euc_reason, "setup.g_euc_m", trial);
    SetOrNote(&errors.g_geo_m, e.g_geo_m, e.g_geo_reason, "setup.g_geo_m", trial);
    trial->setup.errors = errors;
    if (!task.desired.X_OH && task.desired.contact_region) {
      setup_g_desired_m = ContactRegionError(object, Region(task, task.desired, "desired"),
                                             setup_vertices, options_.geodesic)
                              .g_euc_m;
    }
  }

  // Reached grasp (paper Sec. III-A).
  TrialMetrics m = trial->metrics.value_or(TrialMetrics{});
  if (trial->reached && trial->reached->X_OH && task.desired.X_OH && task.initial.X_OH) {
    const PoseError r =
        ReachedPoseError(*task.desired.X_OH, *trial->reached->X_OH, *task.initial.X_OH);
    m.err_pos_m = r.err_pos_m;
    SetOrNote(&m.err_pos_pct, r.err_pos_pct, r.err_pos_pct_reason, "err_pos_pct", trial);
    m.err_or_pct = r.err_or_pct;
    m.progress = Progress(*task.initial.X_OH, *task.desired.X_OH, r);
    trial->notes.erase("err_pos_m");
    trial->notes.erase("err_or_pct");
  } else {
    const std::string reason = !task.desired.X_OH
                                   ? "undefined: the task has no desired hand pose (Level II)"
                                   : "undefined: the trial records no reached hand pose";
    SetOrNote(&m.err_pos_m, std::nullopt, reason, "err_pos_m", trial);
    SetOrNote(&m.err_pos_pct, std::nullopt, reason, "err_pos_pct", trial);
    SetOrNote(&m.err_or_pct, std::nullopt, reason, "err_or_pct", trial);
    m.progress.reset();
  }

  m.geodesic.clear();
  if (!region_level) {
    const std::string reason = "undefined: a Level I task has no desired contact region";
    SetOrNote(&m.g_euc_m, std::nullopt, reason, "g_euc_m", trial);
    SetOrNote(&m.g_geo_m, std::nullopt, reason, "g_geo_m", trial);
  } else if (!trial->reached || trial->reached->contacts.empty()) {
    const std::string reason = "undefined: the trial records no reached contacts";
    SetOrNote(&m.g_euc_m, std::nullopt, reason, "g_euc_m", trial);
    SetOrNote(&m.g_geo_m, std::nullopt, reason, "g_geo_m", trial);
  } else {
    std::vector<std::string> untouched;
    const auto reached = ReachedVertices(object, trial->reached->contacts, trial_dir, meshes_,
                                         &untouched, options_.touch_tolerance_m);
    const ContactError e = ContactRegionError(object, Region(task, task.desired, "desired"),
                                              reached, options_.geodesic);
    SetOrNote(&m.g_euc_m, e.g_euc_m, e.g_euc_reason, "g_euc_m", trial);
    SetOrNote(&m.g_geo_m, e.g_geo_m, e.g_geo_reason, "g_geo_m", trial);
    if (e.g_geo_m) m.geodesic = GeodesicMethodName(options_.geodesic);
    if (!task.desired.X_OH) m.progress = RegionProgress(setup_g_desired_m, e.g_euc_m);
    if (!untouched.empty()) {
      std::string text;
      for (const auto& remark : untouched) text += (text.empty() ? "" : "; ") + remark;
      trial->notes["reached.contacts"] = text;
    } else {
      trial->notes.erase("reached.contacts");
    }
  }
  m.g_min_m = object.g_min_m();
  trial->metrics = m;
}

}  // namespace ihm::scoring
