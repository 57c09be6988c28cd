#include "core/paper_import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

#include <Eigen/Eigenvalues>

#include "core/csv.h"
#include "core/input_error.h"
#include "core/mesh_io.h"
#include "core/mesh_query.h"

namespace ihm {
namespace {

constexpr const char* kSource = "Benchmarking In-Hand Manipulation (Cruciani et al., RA-L 2020)";
// Contacts and normals are compared over this neighbourhood to smooth single-triangle noise.
constexpr double kNormalRadius_m = 0.003;

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

std::string Fmt(double x, int digits = 4) {
  std::ostringstream out;
  out.precision(digits);
  out << x;
  return out.str();
}

std::string FmtVec(const Eigen::Vector3d& v) {
  return "(" + Fmt(v.x()) + ", " + Fmt(v.y()) + ", " + Fmt(v.z()) + ")";
}

struct PalmRow {
  int line = 0;
  std::string object_id;
  std::string paper_name;
  std::string initial_text;            // the raw field: rows sharing it share an initial grasp
  std::vector<double> angles_initial;  // x, y, z, tx, ty, tz
  std::vector<double> angles_desired;

  Pose Initial(EulerOrder euler) const { return PalmPose(angles_initial, euler); }
  Pose Desired(EulerOrder euler) const { return PalmPose(angles_desired, euler); }

  static Pose PalmPose(const std::vector<double>& v, EulerOrder euler) {
    return Pose({v[0], v[1], v[2]}, QuatFromEuler(v[3], v[4], v[5], euler));
  }
};

struct ContactRow {
  int line = 0;
  std::string object_id;
  std::string paper_name;
  int task_number = 0;
  Eigen::Vector3d initial_c1, initial_c2, desired_c1, desired_c2;
  Eigen::Quaterniond initial_R, desired_R;
};

const char* EulerText(EulerOrder euler) {
  return euler == EulerOrder::kRxRyRz ? "R = Rx*Ry*Rz" : "R = Rz*Ry*Rx";
}

Eigen::Quaterniond ParseQuatXyzw(const std::string& text, const std::string& where,
                                 const std::string& column) {
  const auto v = ParseNumberList(text, 4, where, column);
  const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
  if (std::abs(norm - 1.0) > 1e-3) {
    throw InputError(where, column, "not a unit quaternion qx,qy,qz,qw (norm " + Fmt(norm) + ")");
  }
  // The file is scalar-last; Eigen's constructor is scalar-first.
  return Eigen::Quaterniond(v[3] / norm, v[0] / norm, v[1] / norm, v[2] / norm);
}

std::string ObjectIdOrThrow(const std::string& name, const std::string& where) {
  const std::string id = YcbIdOfPaperName(name);
  if (id.empty()) throw InputError(where, "Object", "unknown object \"" + name + "\"");
  return id;
}

void RequireColumns(const CsvRow& row, std::size_t count, const std::string& where) {
  if (row.fields.size() != count) {
    throw InputError(
        where, "",
        "expected " + std::to_string(count) + " columns, got " + std::to_string(row.fields.size()));
  }
}

std::filesystem::path MeshFileOf(const PaperImportOptions& options, const std::string& id) {
  return options.ycb_dir / id / "textured.obj";
}

// The mesh path as a task file in out_dir must write it.
std::filesystem::path MeshPathFromOutDir(const PaperImportOptions& options, const std::string& id) {
  const auto mesh = std::filesystem::absolute(MeshFileOf(options, id)).lexically_normal();
  const auto out = std::filesystem::absolute(options.out_dir).lexically_normal();
  return mesh.lexically_relative(out);
}

Task BaseTask(const PaperImportOptions& options, const std::map<std::string, double>& masses,
              const std::string& id, const std::string& csv_where) {
  const auto mass = masses.find(id);
  if (mass == masses.end()) {
    throw InputError((options.ycb_dir / "masses.csv").string(), id,
                     "no mass listed for the object of " + csv_where);
  }
  Task task;
  task.object.id = id;
  task.object.mesh = MeshPathFromOutDir(options, id);
  task.object.mass_kg = mass->second;
  task.object.friction = options.friction;
  return task;
}

// The paper (Sec. IV-A) summarises its Level I goals: orientations 1.53 to 30.7 % from their
// initial grasps, mean 11.96 %. Reproducing that is the one check the Level I angles allow.
std::string Level1SpanFinding(const std::vector<Task>& tasks, EulerOrder euler) {
  double lo = 1e9, hi = 0.0, sum = 0.0;
  int n = 0;
  for (const Task& t : tasks) {
    if (t.level != 1) continue;
    const double pct = 100 * QuatDistance(t.initial.X_OH->rotation(), t.desired.X_OH->rotation());
    lo = std::min(lo, pct);
    hi = std::max(hi, pct);
    sum += pct;
    ++n;
  }
  if (n == 0) return "no Level I rows";
  return "Level I goal orientations under " + std::string(EulerText(euler)) + ": " + Fmt(lo, 3) +
         " to " + Fmt(hi, 3) + " %, mean " + Fmt(sum / n, 4) + " % over " + std::to_string(n) +
         " tasks (the paper, Sec. IV-A: 1.53 to 30.7 %, mean 11.96 %)";
}

// The Level II task of a Level III one: its contact regions alone are the change (paper
// Sec. II-A). H_i stays, as the grasp a setup makes; the hand pose at the goal is free.
Task RegionTaskOf(const Task& level3, const std::filesystem::path& out_dir) {
  Task task = level3;
  task.level = 2;
  task.name = "paper/level2/" + level3.name.substr(std::string("paper/level3/").size());
  task.file = out_dir / PaperTaskFileName(task.name);
  task.source = level3.source + "; its Level II version (the contact regions alone)";
  task.desired.X_OH.reset();
  task.notes = "The Level II version of " + level3.name +
               ": the desired contact region C_d is the goal and the hand pose there is free; "
               "H_i is kept as the grasp the setup makes. " +
               level3.notes;
  return task;
}

}  // namespace

std::map<std::string, double> ReadYcbMasses(const std::filesystem::path& ycb_dir) {
  const std::filesystem::path file = ycb_dir / "masses.csv";
  std::map<std::string, double> masses;
  const auto rows = ReadCsv(file);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::string where = file.string() + ":" + std::to_string(rows[i].line);
    RequireColumns(rows[i], 2, where);
    masses[Trim(rows[i].fields[0])] = ParseNumberList(rows[i].fields[1], 1, where, "mass_kg")[0];
  }
  return masses;
}

std::string PaperTaskFileName(const std::string& task_name) {
  std::string file_name = task_name.substr(task_name.find('/') + 1);
  std::replace(file_name.begin(), file_name.end(), '/', '-');
  return file_name + ".json";
}

std::string YcbIdOfPaperName(const std::string& paper_name) {
  static const std::map<std::string, std::string> kIds = {
      {"apple", "013_apple"},
      {"banana", "011_banana"},
      {"gelatin box", "009_gelatin_box"},
      {"lego duplo", "073-a_lego_duplo"},
      {"fork", "030_fork"},
      {"orange", "017_orange"},
      {"airplane toy", "072-a_toy_airplane"},
      {"phillips-head screwdriver", "043_phillips_screwdriver"},
      {"spatula", "033_spatula"},
      {"tuna fish can", "007_tuna_fish_can"},
      {"potted meat can", "010_potted_meat_can"},
      {"cracker box", "003_cracker_box"},
  };
  const auto it = kIds.find(Lower(Trim(paper_name)));
  return it == kIds.end() ? std::string() : it->second;
}

Registration RegisterContacts(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& p_O) {
  auto rms_at = [&](const Eigen::Vector3d& t) {
    double sum = 0.0;
    for (const auto& p : p_O) sum += std::pow(ClosestSurfacePoint(mesh, p + t).distance, 2);
    return std::sqrt(sum / static_cast<double>(p_O.size()));
  };
  const Eigen::Vector3d centre = BoundingBox(mesh).center();
  const double rms_identity = rms_at(Eigen::Vector3d::Zero());
  const double rms_centre = rms_at(centre);
  Registration reg;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  reg.candidate = "mesh frame";
  if (rms_centre < rms_identity) {
    t = centre;
    reg.candidate = "bounding-box centre";
  }
  const Eigen::Vector3d t_candidate = t;

  // Gauss–Newton on r_k = n_k · (p_k + t − q_k); directions the contacts do not constrain
  // (e.g. along a flat face) get no update, so the candidate frame is kept there.
  constexpr double kMaxStep_m = 0.002, kMaxShift_m = 0.01, kConstrainedFraction = 0.1;
  double rms = rms_at(t);
  for (int iteration = 0; iteration < 50; ++iteration) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
    for (const auto& p : p_O) {
      const SurfacePoint s = ClosestSurfacePoint(mesh, p + t);
      const Eigen::Vector3d n = s.distance > 1e-12 ? Eigen::Vector3d((p + t - s.point) / s.distance)
                                                   : FaceNormal(mesh, s.face);
      JtJ += n * n.transpose();
      Jtr += n * n.dot(p + t - s.point);
    }
    // Pseudo-inverse over the well-constrained directions only: along a flat face the scan's
    // noise would otherwise drag the frame sideways for no real gain.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(JtJ);
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    const double largest = eigen.eigenvalues().maxCoeff();
    for (int k = 0; k < 3; ++k) {
      const double lambda = eigen.eigenvalues()(k);
      if (lambda < kConstrainedFraction * largest) continue;
      const Eigen::Vector3d axis = eigen.eigenvectors().col(k);
      step -= axis * (axis.dot(Jtr) / lambda);
    }
    if (step.norm() > kMaxStep_m) step *= kMaxStep_m / step.norm();
    // Backtracking: the closest points change under the step, so a full step can overshoot.
    bool improved = false;
    for (int halving = 0; halving < 10 && !improved; ++halving, step /= 2.0) {
      Eigen::Vector3d next = t + step;
      if ((next - t_candidate).norm() > kMaxShift_m) {
        next = t_candidate + (next - t_candidate) * (kMaxShift_m / (next - t_candidate).norm());
      }
      const double next_rms = rms_at(next);
      if (next_rms < rms) {
        improved = true;
        t = next;
        rms = next_rms;
      }
    }
    if (!improved || step.norm() < 1e-8) break;
  }
  // Micrometres are far below the data's 1 mm rounding; keep the written frame readable.
  t = (t * 1e6).array().round() / 1e6;
  reg.X_MO = Pose::FromTranslation(t);
  for (const auto& p : p_O)
    reg.contact_distance_m.push_back(ClosestSurfacePoint(mesh, p + t).distance);
  // Fingertips face each other when the outward normal at each points away from the other tip.
  for (std::size_t k = 0; k + 1 < p_O.size(); k += 2) {
    const Eigen::Vector3d u = (p_O[k + 1] - p_O[k]).normalized();  // tip 1 → tip 2
    const Eigen::Vector3d q1 = ClosestSurfacePoint(mesh, p_O[k] + t).point;
    const Eigen::Vector3d q2 = ClosestSurfacePoint(mesh, p_O[k + 1] + t).point;
    const Eigen::Vector3d n1 = MeanNormalNear(mesh, q1, kNormalRadius_m);
    const Eigen::Vector3d n2 = MeanNormalNear(mesh, q2, kNormalRadius_m);
    reg.facing_cos.push_back(std::min(-n1.dot(u), n2.dot(u)));
  }
  return reg;
}

PaperImport ImportPaperTasks(const std::vector<std::filesystem::path>& csv_files,
                             const PaperImportOptions& options) {
  std::vector<PalmRow> palm_rows;
  std::vector<ContactRow> contact_rows;
  std::filesystem::path palm_file, contact_file;

  for (const auto& file : csv_files) {
    const auto rows = ReadCsv(file);
    if (rows.empty()) throw InputError(file.string(), "", "empty CSV file");
    const auto& header = rows[0].fields;
    auto where_of = [&](const CsvRow& row) {
      return file.string() + ":" + std::to_string(row.line);
    };
    if (header.size() == 3 && Trim(header[1]) == "Initial palm pose") {
      palm_file = file;
      for (std::size_t i = 1; i < rows.size(); ++i) {
        const std::string where = where_of(rows[i]);
        RequireColumns(rows[i], 3, where);
        PalmRow r;
        r.line = rows[i].line;
        r.paper_name = Trim(rows[i].fields[0]);
        r.object_id = ObjectIdOrThrow(r.paper_name, where);
        r.initial_text = rows[i].fields[1];
        r.angles_initial = ParseNumberList(rows[i].fields[1], 6, where, "Initial palm pose");
        r.angles_desired = ParseNumberList(rows[i].fields[2], 6, where, "Desired palm pose");
        palm_rows.push_back(r);
      }
    } else if (header.size() == 8 && Trim(header[2]) == "Initial contact1") {
      contact_file = file;
      for (std::size_t i = 1; i < rows.size(); ++i) {
        const std::string where = where_of(rows[i]);
        RequireColumns(rows[i], 8, where);
        const auto& f = rows[i].fields;
        ContactRow r;
        r.line = rows[i].line;
        r.paper_name = Trim(f[0]);
        r.object_id = ObjectIdOrThrow(r.paper_name, where);
        const double task_number = ParseNumberList(f[1], 1, where, "Task")[0];
        r.task_number = static_cast<int>(task_number);
        if (r.task_number != task_number || r.task_number < 0) {
          throw InputError(where, "Task", "expected a task number, got \"" + f[1] + "\"");
        }
        auto vec = [&](int column, const char* name) {
          const auto v = ParseNumberList(f[column], 3, where, name);
          return Eigen::Vector3d(v[0], v[1], v[2]);
        };
        r.initial_c1 = vec(2, "Initial contact1");
        r.initial_c2 = vec(3, "Initial contact2");
        r.initial_R = ParseQuatXyzw(f[4], where, "Initial orientation");
        r.desired_c1 = vec(5, "Desired contact1");
        r.desired_c2 = vec(6, "Desired contact2");
        r.desired_R = ParseQuatXyzw(f[7], where, "Desired orientation");
        contact_rows.push_back(r);
      }
    } else {
      throw InputError(file.string() + ":1", "",
                       "not a bih_dataset CSV (expected the header of "
                       "hand_poses.csv or level3_contacts.csv)");
    }
  }

  PaperImport result;
  const auto masses = ReadYcbMasses(options.ycb_dir);

  // A Level III row of hand_poses.csv is the last row of an object listed in the contacts file,
  // with an initial pose no other row shares; Level I rows come in groups of five per initial
  // grasp.
  std::map<std::string, int> last_row_of_object;
  std::map<std::string, int> rows_with_initial;
  for (std::size_t i = 0; i < palm_rows.size(); ++i) {
    last_row_of_object[palm_rows[i].object_id] = static_cast<int>(i);
    ++rows_with_initial[palm_rows[i].object_id + "|" + palm_rows[i].initial_text];
  }
  std::map<std::string, const PalmRow*> level3_palm_row;
  std::map<std::string, int> grasp_index_of;  // object|initial text → 1, 2, ...
  std::map<std::string, int> grasps_of_object, desired_count;
  for (std::size_t i = 0; i < palm_rows.size(); ++i) {
    const PalmRow& r = palm_rows[i];
    const std::string where = palm_file.string() + ":" + std::to_string(r.line);
    const bool in_contacts =
        std::any_of(contact_rows.begin(), contact_rows.end(),
                    [&](const ContactRow& c) { return c.object_id == r.object_id; });
    const bool unique_initial = rows_with_initial[r.object_id + "|" + r.initial_text] == 1;
    if (unique_initial && last_row_of_object[r.object_id] == static_cast<int>(i)) {
      if (in_contacts) {
        level3_palm_row[r.object_id] = &r;
      } else {
        result.findings.push_back(where + ": " + r.paper_name +
                                  " row looks like a Level III row (an initial pose no other row "
                                  "shares) but no level3_contacts.csv row matches it; skipped");
      }
      continue;
    }
    const std::string key = r.object_id + "|" + r.initial_text;
    if (!grasp_index_of.count(key)) grasp_index_of[key] = ++grasps_of_object[r.object_id];
    const int grasp = grasp_index_of[key];
    const int desired = ++desired_count[key];

    Task task = BaseTask(options, masses, r.object_id, where);
    task.name = "paper/level1/" + r.object_id + "-i" + std::to_string(grasp) + "-d" +
                std::to_string(desired);
    task.file = options.out_dir / PaperTaskFileName(task.name);
    task.level = 1;
    task.source = std::string(kSource) + ", Level I, " + r.paper_name + ", hand_poses.csv line " +
                  std::to_string(r.line);
    task.initial.X_OH = r.Initial(options.euler_level1);
    task.desired.X_OH = r.Desired(options.euler_level1);
    task.notes = std::string(
                     "Allegro-hand palm poses of the bih_dataset, read in the google_16k mesh "
                     "frame (X_MO = identity, an assumption: the rows put every initial palm "
                     "1-8 cm outside its mesh). Euler angles read as ") +
                 EulerText(options.euler_level1) +
                 ". Only the relative change T = H_d * inverse(H_i) matters across robots. Object "
                 "friction is not given by the paper; " +
                 Fmt(options.friction) + " is assumed.";
    result.tasks.push_back(task);
  }

  if (!palm_rows.empty())
    result.findings.push_back(Level1SpanFinding(result.tasks, options.euler_level1));

  for (const ContactRow& c : contact_rows) {
    const std::string where = contact_file.string() + ":" + std::to_string(c.line);
    const TriangleMesh mesh = LoadMesh(MeshFileOf(options, c.object_id));
    const std::vector<Eigen::Vector3d> tips = {c.initial_c1, c.initial_c2, c.desired_c1,
                                               c.desired_c2};
    Registration reg = RegisterContacts(mesh, tips);
    reg.object_id = c.object_id;

    // The gripper sits at the midpoint of its fingertips (paper Sec. IV-B).
    const Pose X_OH_initial((c.initial_c1 + c.initial_c2) / 2.0, c.initial_R);
    const Pose X_OH_desired((c.desired_c1 + c.desired_c2) / 2.0, c.desired_R);

    // Cross-check against the palm-pose row of the same task, when given.
    if (const auto it = level3_palm_row.find(c.object_id); it != level3_palm_row.end()) {
      const PalmRow& p = *it->second;
      const std::string palm_where = palm_file.string() + ":" + std::to_string(p.line);
      const std::pair<const char*, std::pair<Pose, Pose>> ends[] = {
          {"initial", {p.Initial(options.euler_level3), X_OH_initial}},
          {"desired", {p.Desired(options.euler_level3), X_OH_desired}}};
      for (const auto& [end, poses] : ends) {
        const double dp = (poses.first.translation() - poses.second.translation()).norm();
        const double dq = QuatDistance(poses.first.rotation(), poses.second.rotation());
        std::string line = palm_where + ": " + c.paper_name + " Level III " + end + ": ";
        if (dp > 1e-3) {
          line += "palm position " + FmtVec(poses.first.translation()) +
                  " differs from the fingertip midpoint " + FmtVec(poses.second.translation()) +
                  " of " + where + " by " + Fmt(dp * 1000, 3) +
                  " mm (data slip); the contacts file is used. ";
        } else {
          line += "position agrees with the contacts file (" + Fmt(dp * 1000, 2) + " mm). ";
        }
        line += "Orientation " + std::string(dq <= 0.01 ? "agrees" : "DISAGREES") +
                " with the contacts file's quaternion (Eq. 3 distance " + Fmt(100 * dq, 3) +
                " %) under " + EulerText(options.euler_level3) + ".";
        result.findings.push_back(line);
      }
    }

    // The hand's z axis should run along the fingertip line (formats/README.md); say how far off.
    for (const auto& [end, X_OH, c1, c2] :
         {std::tuple{"initial", X_OH_initial, c.initial_c1, c.initial_c2},
          std::tuple{"desired", X_OH_desired, c.desired_c1, c.desired_c2}}) {
      const double cos_angle =
          (X_OH.rotation() * Eigen::Vector3d::UnitZ()).dot((c2 - c1).normalized());
      const double angle_deg =
          std::acos(std::clamp(cos_angle, -1.0, 1.0)) * 180.0 / 3.14159265358979;
      if (angle_deg > 1.0) {
        result.findings.push_back(where + ": " + c.paper_name + " Level III " + end +
                                  ": the gripper's z axis is " + Fmt(angle_deg, 3) +
                                  " degrees from the line contact 1 -> contact 2");
      }
    }

    Task task = BaseTask(options, masses, c.object_id, where);
    task.name = "paper/level3/" + c.object_id + "-task" + std::to_string(c.task_number);
    task.file = options.out_dir / PaperTaskFileName(task.name);
    task.level = 3;
    task.source = std::string(kSource) + ", Level III, " + c.paper_name + ", region task " +
                  std::to_string(c.task_number) + ", level3_contacts.csv line " +
                  std::to_string(c.line);
    task.object.X_MO = reg.X_MO;
    task.initial.X_OH = X_OH_initial;
    task.initial.contacts_O = {c.initial_c1, c.initial_c2};
    task.desired.X_OH = X_OH_desired;
    task.desired.contacts_O = {c.desired_c1, c.desired_c2};
    ContactRegion disc;
    disc.kind = ContactRegion::Kind::kAroundContacts;
    disc.radius_m = options.region_radius_m;
    task.initial.contact_region = disc;
    task.desired.contact_region = disc;
    const double worst =
        *std::max_element(reg.contact_distance_m.begin(), reg.contact_distance_m.end());
    task.notes =
        "ABB YuMi fingertip contacts of the bih_dataset; the gripper pose is their midpoint with "
        "the "
        "listed orientation (hand z axis from contact 1 to contact 2). X_MO registered to the "
        "google_16k mesh (candidate: " +
        reg.candidate +
        ", translation refined); the four "
        "contacts lie within " +
        Fmt(worst * 1000, 2) +
        " mm of the mesh surface. The paper's "
        "region meshes are not public: C_i and C_d are geodesic discs of " +
        Fmt(options.region_radius_m * 100, 3) +
        " cm around the contacts. Object friction is "
        "not given by the paper; " +
        Fmt(options.friction) + " is assumed.";
    result.tasks.push_back(task);
    result.tasks.push_back(RegionTaskOf(task, options.out_dir));
    result.registrations.push_back(reg);
  }
  return result;
}

}  // namespace ihm
