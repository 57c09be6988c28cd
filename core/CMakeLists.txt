# core: poses, meshes, tasks, scenes, trial records, logs and the paper importer. Eigen, assimp,
# nlohmann_json and zlib only; nothing here knows a physics engine.
add_library(ihm_core
  check.cc
  format.cc
  input_error.cc
  input_file.cc
  json_keys.cc
  pose.cc
  mesh.cc
  mesh_io.cc
  mesh_query.cc
  mesh_distance.cc
  triangle_bvh.cc
  task.cc
  task_assets.cc
  scene.cc
  trial.cc
  log.cc
  trial_overlays.cc
  csv.cc
  sha256.cc
  gzip.cc
  paper_import.cc
  recording.cc
  internal/json_node.cc
  internal/text_file.cc
)
add_library(ihm::core ALIAS ihm_core)
target_include_directories(ihm_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ihm_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp ZLIB::ZLIB ihm_warnings)
