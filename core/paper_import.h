#pragma once
// Importer for the task data published with "Benchmarking In-Hand Manipulation" (bih_dataset):
// hand_poses.csv (palm poses, Level I and III) and level3_contacts.csv (YuMi fingertip contacts,
// Level III). See docs/paper-tasks.md for every decision it makes.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/mesh.h"
#include "core/pose.h"
#include "core/task.h"

namespace ihm {

struct PaperImportOptions {
  // How hand_poses.csv's three angles compose, per kind of row. Rx·Ry·Rz reproduces the
  // quaternions of level3_contacts.csv for the Level III rows; Rz·Ry·Rx reproduces the paper's
  // Sec. IV-A orientation figures for the Level I rows (1.53 to 30.7 %, mean 11.96 %), which
  // Rx·Ry·Rz does not (its maximum is 35.0 %). See docs/paper-tasks.md.
  EulerOrder euler_level1 = EulerOrder::kRzRyRx;
  EulerOrder euler_level3 = EulerOrder::kRxRyRz;
  // Holds <ycb id>/textured.obj and masses.csv.
  std::filesystem::path ycb_dir = "data/ycb";
  // Where the task files will live: mesh paths in them are written relative to it.
  std::filesystem::path out_dir = "scenes/tasks/paper";
  // Radius of the geodesic discs that stand in for the paper's unpublished region meshes.
  double region_radius_m = 0.01;
  // Object friction coefficient written into every task (the paper gives none).
  double friction = 0.5;
};

// How a Level III row was registered to its google_16k mesh.
struct Registration {
  std::string object_id;
  std::string candidate;                   // "mesh frame" or "bounding-box centre"
  Pose X_MO;                               // after refinement
  std::vector<double> contact_distance_m;  // each fingertip contact to the mesh surface
  std::vector<double> facing_cos;          // per fingertip pair: worst n·(±u) of its two normals
};

struct PaperImport {
  // 100 Level I, 4 Level III and their 4 Level II versions for the shipped CSVs; each task's `file`
  // is where it belongs in out_dir, so its relative mesh path already resolves.
  std::vector<Task> tasks;
  std::vector<Registration> registrations;
  std::vector<std::string> findings;  // data slips and cross-check results, one line each
};

// Reads the given CSV files (recognised by their header row). Throws InputError naming file:line
// and column for malformed rows, unknown objects, non-unit quaternions or a missing mesh.
PaperImport ImportPaperTasks(const std::vector<std::filesystem::path>& csv_files,
                             const PaperImportOptions& options);

// "paper/level1/013_apple-i1-d1" → "level1-013_apple-i1-d1.json".
std::string PaperTaskFileName(const std::string& task_name);

// The paper's object names (e.g. "Phillips-head screwdriver") → YCB ids; empty when unknown.
std::string YcbIdOfPaperName(const std::string& paper_name);

// Translation-only registration of contact points p_O to a mesh: tries X_MO = identity and
// X_MO = translation to the bounding-box centre, keeps the one with the smaller RMS surface
// distance, then refines the translation by damped Gauss–Newton on point-to-surface distances.
Registration RegisterContacts(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& p_O);

// The YCB masses (kg) by object id from `ycb_dir`/masses.csv. Throws InputError naming the line.
std::map<std::string, double> ReadYcbMasses(const std::filesystem::path& ycb_dir);

}  // namespace ihm
