#pragma once
// The manipulation graph of a task's object, built once per object, gripper and options and kept
// on disk: <cache>/dmg/<key>.json, where the key is the SHA-256 of the mesh file's bytes, the
// task's X_MO, the gripper's dimensions, the options and the graph format. A cached file that
// cannot be read back is rebuilt (and said so), never trusted.
#include <filesystem>
#include <string>

#include "core/task.h"
#include "fixtures/gripper_model.h"
#include "planning/manipulation_graph.h"

namespace ihm::planning {

// $IHMBENCH_CACHE, else $XDG_CACHE_HOME/ihmbench, else $HOME/.cache/ihmbench, else
// ./.ihmbench-cache.
std::filesystem::path DefaultCacheDir();

std::string GraphKey(const Task& task, const fixtures::GripperModel& gripper,
                     const GraphOptions& options);

struct CachedGraph {
  ManipulationGraph graph;
  bool from_cache = false;
  double offline_s = 0.0;      // loading the mesh and building or reading the graph
  std::filesystem::path file;  // where it is kept; empty when `cache_dir` was empty
  std::string note;            // e.g. why a cached file was rebuilt
};

// The graph of the task's object in the task frame O. An empty `cache_dir` builds without
// caching. Throws InputError for a missing mesh.
CachedGraph GraphForTask(const Task& task, const fixtures::GripperModel& gripper,
                         const GraphOptions& options, const std::filesystem::path& cache_dir);

}  // namespace ihm::planning
