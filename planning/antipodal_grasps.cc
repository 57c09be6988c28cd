#include "planning/antipodal_grasps.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include "core/triangle_bvh.h"

namespace ihm::planning {
namespace {

constexpr double kPatchTolerance_m = 0.0005;  // surface this close to a pad plane touches it
constexpr double kWantedPatch_m = 0.006;

std::optional<RayHit> FirstHit(const TriangleMesh& mesh_O, const GraspSamplingOptions& options,
                               const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
  return options.bvh ? options.bvh->FirstHit(mesh_O, origin, direction)
                     : FirstRayHit(mesh_O, origin, direction);
}

}  // namespace

namespace {

// The grasp of a hand at X_OH whose pads touch at p0 (finger 0) and p1, with its measures.
AntipodalGrasp MakeGrasp(const TriangleMesh& mesh_O, const Eigen::Vector3d& com_O,
                         const fixtures::GripperModel& gripper, const Pose& X_OH,
                         const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double alignment) {
  AntipodalGrasp g;
  g.X_OH = X_OH;
  g.contact_O[0] = p0;
  g.contact_O[1] = p1;
  g.width_m = (p1 - p0).norm();
  g.alignment = alignment;
  const Eigen::Vector3d z = X_OH.rotation() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d to_com = com_O - X_OH.translation();
  g.com_distance_m = (to_com - z * z.dot(to_com)).norm();
  const Eigen::Vector2d patch = ContactPatchSides(mesh_O, gripper, X_OH, g.width_m);
  g.contact_patch_m = patch.x();
  g.twist_radius_m = 0.5 * patch.norm();
  return g;
}

}  // namespace

bool GripHoldsWeight(const AntipodalGrasp& grasp, const fixtures::GripperModel& gripper,
                     const GraspSamplingOptions& options) {
  if (options.mass_kg <= 0.0) return true;
  const double weight_n = options.mass_kg * 9.81;
  const double friction_n = 2.0 * options.friction * gripper.max_force_n;
  constexpr double kWeightSafety = 1.5;
  if (weight_n * kWeightSafety > friction_n) return false;
  return weight_n * grasp.com_distance_m <= friction_n * grasp.twist_radius_m;
}

double AntipodalGrasp::cost_m() const {
  return com_distance_m + 2.0 * std::max(0.0, kWantedPatch_m - contact_patch_m);
}

double ContactPatch(const TriangleMesh& mesh_O, const fixtures::GripperModel& g, const Pose& X_OH,
                    double width_m) {
  return ContactPatchSides(mesh_O, g, X_OH, width_m).minCoeff();
}

Eigen::Vector2d ContactPatchSides(const TriangleMesh& mesh_O, const fixtures::GripperModel& g,
                                  const Pose& X_OH, double width_m) {
  const Pose X_HO = X_OH.inverse();
  Eigen::AlignedBox2d patch[2];
  for (const auto& v_O : mesh_O.vertices) {
    const Eigen::Vector3d p = X_HO * v_O;
    if (std::abs(p.x()) > g.pad_size_m.x() / 2 || std::abs(p.y()) > g.pad_size_m.y() / 2) continue;
    if (std::abs(std::abs(p.z()) - width_m / 2) > kPatchTolerance_m) continue;
    patch[p.z() > 0].extend(Eigen::Vector2d(p.x(), p.y()));
  }
  // The smaller patch's sides, smaller first (zero where a pad touches nothing).
  Eigen::Vector2d sides[2];
  for (int k = 0; k < 2; ++k) {
    sides[k] = patch[k].isEmpty() ? Eigen::Vector2d(Eigen::Vector2d::Zero())
                                  : Eigen::Vector2d(patch[k].sizes());
    if (sides[k].x() > sides[k].y()) std::swap(sides[k].x(), sides[k].y());
  }
  return sides[0].x() <= sides[1].x() ? sides[0] : sides[1];
}

double OpeningWidth(const std::vector<Eigen::Vector3d>& points_O, const fixtures::GripperModel& g,
                    const Pose& X_OH, double margin_m) {
  const Pose X_HO = X_OH.inverse();
  double reach = 0.0;
  for (const auto& v_O : points_O) {
    const Eigen::Vector3d p = X_HO * v_O;
    const bool in_sweep = p.x() <= g.pad_size_m.x() / 2 + margin_m &&
                          p.x() >= g.pad_size_m.x() / 2 - g.finger_length_m - margin_m &&
                          std::abs(p.y()) <= g.pad_size_m.y() / 2 + margin_m;
    // Beyond the open pads' outer faces the fingers never reach.
    const bool reachable = std::abs(p.z()) <= g.max_width_m / 2 + g.pad_size_m.z();
    if (in_sweep && reachable) reach = std::max(reach, std::abs(p.z()));
  }
  return 2.0 * reach;
}

bool HandClearsObject(const TriangleMesh& mesh_O, const fixtures::GripperModel& g, const Pose& X_OH,
                      double width_m, double tolerance_m) {
  const Pose X_HO = X_OH.inverse();
  const double front = g.pad_size_m.x() / 2, back = front - g.finger_length_m;
  for (const auto& v_O : mesh_O.vertices) {
    const Eigen::Vector3d p = X_HO * v_O;
    // Each finger, along its whole length, sweeps from the full stroke to the contact plane: no
    // part of the object may lie in that sweep (the trial's setup opens the hand past any).
    const bool in_finger_span =
        p.x() > back && p.x() < front && std::abs(p.y()) < g.pad_size_m.y() / 2;
    const double beyond_pad = std::abs(p.z()) - width_m / 2;
    if (in_finger_span && beyond_pad > tolerance_m &&
        std::abs(p.z()) <= g.max_width_m / 2 + g.pad_size_m.z())
      return false;
    const bool in_palm = p.x() < back && p.x() > back - g.palm_size_m.x() &&
                         std::abs(p.y()) < g.palm_size_m.y() / 2 &&
                         std::abs(p.z()) < g.palm_size_m.z() / 2;
    if (in_palm) return false;
  }
  return true;
}

std::vector<AntipodalGrasp> SampleAntipodalGrasps(const TriangleMesh& mesh_O,
                                                  const Eigen::Vector3d& com_O,
                                                  const fixtures::GripperModel& gripper,
                                                  const GraspSamplingOptions& options) {
  std::mt19937_64 rng(options.seed);
  const double cone_cos = 1.0 / std::sqrt(1.0 + options.friction * options.friction);
  std::vector<AntipodalGrasp> found;
  for (const SurfaceSample& s : SampleSurface(mesh_O, options.surface_samples, rng)) {
    const Eigen::Vector3d n0 = FaceNormal(mesh_O, s.face);
    if (n0.squaredNorm() < 0.5) continue;
    const Eigen::Vector3d z = -n0;  // into the object, from finger 0 towards finger 1
    const auto hit = FirstHit(mesh_O, options, s.point, z);
    if (!hit) continue;
    const Eigen::Vector3d n1 = FaceNormal(mesh_O, hit->face);
    const double width = hit->t;
    if (n1.dot(z) < cone_cos || width < options.min_width_m ||
        width + options.clearance_m > gripper.max_width_m)
      continue;
    const Eigen::Vector3d p1 = s.point + width * z, centre = 0.5 * (s.point + p1);
    // Approach directions about the contact line; prefer the one that reaches towards the centre
    // of mass from outside, among those whose fingers and palm clear the object.
    const Eigen::Vector3d u = z.unitOrthogonal(), v = z.cross(u);
    std::optional<Pose> best;
    double best_reach = -1e9;
    for (int k = 0; k < options.approach_angles; ++k) {
      const double angle = 2.0 * M_PI * k / options.approach_angles;
      const Eigen::Vector3d x = std::cos(angle) * u + std::sin(angle) * v;
      Eigen::Matrix3d R;
      R.col(0) = x;
      R.col(1) = z.cross(x);
      R.col(2) = z;
      const Pose X_OH(centre, Eigen::Quaterniond(R));
      const double reach = x.dot(com_O - centre);
      if (reach > best_reach && HandClearsObject(mesh_O, gripper, X_OH, width) &&
          OpeningWidth(mesh_O.vertices, gripper, X_OH, options.hull_standoff_m) +
                  2 * options.hull_standoff_m <=
              gripper.max_width_m) {
        best = X_OH;
        best_reach = reach;
      }
    }
    if (!best) continue;
    const AntipodalGrasp grasp = MakeGrasp(mesh_O, com_O, gripper, *best, s.point, p1, n1.dot(z));
    if (GripHoldsWeight(grasp, gripper, options)) found.push_back(grasp);
  }
  std::stable_sort(
      found.begin(), found.end(), [](const AntipodalGrasp& a, const AntipodalGrasp& b) {
        // Cost in 5 mm bins, then alignment: nearly central, flat and square first.
        const long bin_a = std::lround(a.cost_m() / 0.005), bin_b = std::lround(b.cost_m() / 0.005);
        return bin_a != bin_b ? bin_a < bin_b : a.alignment > b.alignment;
      });
  // One grasp per place: drop those within 5 mm (both contacts) of a better one.
  std::vector<AntipodalGrasp> out;
  for (const auto& g : found) {
    const bool duplicate = std::any_of(out.begin(), out.end(), [&](const AntipodalGrasp& k) {
      return (k.contact_O[0] - g.contact_O[0]).norm() < 0.005 &&
             (k.contact_O[1] - g.contact_O[1]).norm() < 0.005;
    });
    if (!duplicate) out.push_back(g);
  }
  return out;
}

std::optional<AntipodalGrasp> PinchAt(const TriangleMesh& mesh_O, const Eigen::Vector3d& com_O,
                                      const fixtures::GripperModel& gripper, const Pose& X_OH_guess,
                                      const GraspSamplingOptions& options) {
  const Eigen::Vector3d z = X_OH_guess.rotation() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d origin = X_OH_guess.translation();
  const double start =
      gripper.max_width_m / 2 + gripper.pad_size_m.z();  // the open pads' outer faces
  const auto hit0 = FirstHit(mesh_O, options, origin - start * z, z);
  const auto hit1 = FirstHit(mesh_O, options, origin + start * z, -z);
  if (!hit0 || !hit1) return std::nullopt;
  const double cone_cos = 1.0 / std::sqrt(1.0 + options.friction * options.friction);
  const Eigen::Vector3d n0 = FaceNormal(mesh_O, hit0->face), n1 = FaceNormal(mesh_O, hit1->face);
  if (-n0.dot(z) < cone_cos || n1.dot(z) < cone_cos) return std::nullopt;  // each faces its pad
  const Eigen::Vector3d p0 = origin - start * z + hit0->t * z,
                        p1 = origin + start * z - hit1->t * z;
  const double width = (p1 - p0).dot(z);
  if (width < options.min_width_m || width + options.clearance_m > gripper.max_width_m)
    return std::nullopt;
  const Pose X_OH(0.5 * (p0 + p1), X_OH_guess.rotation());
  if (!HandClearsObject(mesh_O, gripper, X_OH, width)) return std::nullopt;
  const AntipodalGrasp grasp =
      MakeGrasp(mesh_O, com_O, gripper, X_OH, p0, p1, std::min(-n0.dot(z), n1.dot(z)));
  if (!GripHoldsWeight(grasp, gripper, options)) return std::nullopt;
  return grasp;
}

GripperGrasps GraspsForSmallestGripper(const TriangleMesh& mesh_O, const Eigen::Vector3d& com_O,
                                       const std::vector<std::string>& presets,
                                       const GraspSamplingOptions& options) {
  GripperGrasps out;
  for (const std::string& preset : presets) {
    GripperSpec spec;
    spec.preset = preset;
    out.gripper = fixtures::GripperFromSpec(spec, "gripper presets", "preset");
    out.grasps = SampleAntipodalGrasps(mesh_O, com_O, out.gripper, options);
    if (!out.grasps.empty()) break;
  }
  return out;
}

}  // namespace ihm::planning
