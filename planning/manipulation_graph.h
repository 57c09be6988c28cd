#pragma once
// The Dexterous Manipulation Graph (Cruciani et al., IROS 2018) for a parallel gripper: the
// object surface cut into small areas, at each area the finger orientations (angles about the
// grasp axis) at which the gripper clears the object, and links between neighbouring areas on one
// face. An in-hand path is a walk on it: rotations about the grasp axis inside an area's free
// angles, and translations of the contact to a neighbouring area at an angle free in both.
//
// Finger 1 (the hand's −z side) is the graph's contact: it touches an area, the hand's z axis
// is the area's inward normal, and finger 2 lands where that axis leaves the object. An area's
// angle φ puts the hand's x axis at cos φ·t1 + sin φ·t2 (t1 = tangent, t2 = z × t1), so that a
// growing φ is a right-handed turn about the hand's z: H · Rz(θ) turns φ by θ.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/mesh.h"
#include "core/pose.h"
#include "core/task.h"
#include "core/triangle_bvh.h"
#include "fixtures/gripper_model.h"
#include "planning/region_goal.h"

namespace ihm::planning {

struct GraphOptions {
  double area_size_m = 0.01;  // an area's diameter: faces join it within half of this of its seed
  double area_normal_deg = 25.0;  // and turned at most this far from the seed's normal
  double edge_normal_deg = 30.0;  // neighbours further apart are across an edge: no translation
  int angle_steps = 36;           // finger orientations per area (every 10°)
  double friction = 0.5;          // finger 2's surface within the friction cone of the grasp axis
  double clearance_m = 0.004;     // the stroke must exceed the width by this much
  double min_width_m = 0.002;
  double collision_tolerance_m = 0.001;  // surface this close to the palm counts as touching it
  // Finger 1 may seat on surface this far proud of the area's contact (the scans' bumps and
  // bulges: the paper's cracker box is 64 to 71 mm thick across one grasp).
  double seat_tolerance_m = 0.003;
};

// How the pads close at one angle: finger 1's plane (≤ 0: proud of the contact, along the hand's
// z) and the width between the pads.
struct Pinch {
  double finger1_z = 0.0;
  double width_m = 0.0;
};
// The pinch of a hand at each of the options' angle steps about an area's normal (step k at
// k · 2π / angle_steps), against object vertices given in the area's (t1, t2, inward normal)
// coordinates from its contact; none where finger 1 would seat more than seat_tolerance_m away,
// the width leaves the stroke, or the palm meets the object (*why, when given, says which per
// step).
std::vector<std::optional<Pinch>> PinchesAround(const std::vector<Eigen::Vector3d>& local,
                                                const fixtures::GripperModel& gripper,
                                                const GraphOptions& options,
                                                std::vector<std::string>* why = nullptr);

struct SurfaceArea {
  std::vector<int> faces;
  Eigen::Vector3d contact_O =
      Eigen::Vector3d::Zero();  // finger 1's point: the face centre nearest the area's centroid
  Eigen::Vector3d normal_O = Eigen::Vector3d::Zero();    // outward, area-weighted
  Eigen::Vector3d tangent_O = Eigen::Vector3d::Zero();   // t1, angle 0
  Eigen::Vector3d opposite_O = Eigen::Vector3d::Zero();  // finger 2's point
  double width_m = 0.0;  // between the pads; 0 when no pinch from this area fits the gripper
  int opposite_area = -1;
  std::vector<char> angle_free;  // per angle step: the hand at that angle clears the object
};

// A translation from one area to a neighbour: the same hand orientation reads `angle_offset_rad`
// more in the neighbour's tangent basis.
struct AreaLink {
  int to = -1;
  double angle_offset_rad = 0.0;
  double distance_m = 0.0;
};

// One move of an in-hand path, and the grasp after it.
struct InHandStep {
  enum class Kind { kRotate, kTranslate };
  Kind kind = Kind::kRotate;
  double angle_rad = 0.0;  // rotate: about the hand's z, H · Rz(angle)
  Eigen::Vector3d displacement_O = Eigen::Vector3d::Zero();  // translate: the hand's, in O
  Pose X_OH_after;
  Eigen::Vector3d contacts_after_O[2];  // finger 1, finger 2
};

struct InHandPlan {
  bool found = false;
  std::string reason;             // why there is no plan
  std::vector<InHandStep> steps;  // empty for the identity
  Pose X_OH_final;                // the planned final grasp
  Eigen::Vector3d contacts_final_O[2];
  std::vector<int> areas;  // the areas finger 1 crosses, first to last
  double plan_s = 0.0;     // wall-clock time of the search
};

class ManipulationGraph {
 public:
  // Builds the graph of `mesh_O` (closed, outward wound, in the task frame O) for `gripper`.
  static ManipulationGraph Build(TriangleMesh mesh_O, const fixtures::GripperModel& gripper,
                                 const GraphOptions& options = {});
  // Reads a graph written by Save for this very mesh; throws InputError naming the file on any
  // mismatch (another mesh, format or version).
  static ManipulationGraph Load(const std::filesystem::path& file, TriangleMesh mesh_O);
  void Save(const std::filesystem::path& file) const;

  // A path from the initial to the desired grasp (hand poses X_OH; contacts optional: without
  // them finger 1's contact is where the hand's −z pad meets the surface). The last translation
  // ends at the desired contact itself, not at its area's centre: areas are the graph's
  // resolution, not the execution's. No plan, with the reason, when a grasp is not a pinch this
  // gripper can make or no walk joins them.
  InHandPlan Plan(const GraspSpec& initial, const GraspSpec& desired) const;
  // A path from the initial grasp to a pinch with both pads in a desired region (a Level II
  // task: the hand pose is free): of the pinches a walk reaches, the one whose farther pad lies
  // least outside the region, then the shortest walk; the pads end on that area's contacts, the
  // hand at the angle it arrives at. No plan, with the reason, when every reachable pinch has a pad
  // more than a quarter of an area outside the region (areas are the graph's resolution; their
  // contacts lie about half an area apart).
  InHandPlan PlanToRegion(const GraspSpec& initial, const RegionGoal& region) const;

  const std::vector<SurfaceArea>& areas() const { return areas_; }
  const std::vector<std::vector<AreaLink>>& links() const { return links_; }
  const GraphOptions& options() const { return options_; }
  const fixtures::GripperModel& gripper() const { return gripper_; }
  const TriangleMesh& mesh() const { return mesh_O_; }
  int node_count() const { return static_cast<int>(nodes_.size()); }
  // The area finger 1 touches at p_O when the hand's closing axis is z_O; -1 when none faces it.
  int AreaAt(const Eigen::Vector3d& p_O, const Eigen::Vector3d& z_O) const;
  // The hand orientation at an area and angle (module comment).
  Eigen::Matrix3d HandRotation(int area, double angle_rad) const;
  double AngleAt(int area, const Eigen::Matrix3d& R_OH) const;

 private:
  // A node: one area and one run of consecutive free angle steps (the run may wrap round).
  struct Node {
    int area = -1;
    int first_step = 0;
    int length = 0;  // == angle_steps: every angle is free
    bool Holds(int step, int steps) const {
      return ((step - first_step) % steps + steps) % steps < length;
    }
  };
  struct NodeLink {
    int to = -1;         // node
    int area_link = -1;  // index into links_[nodes_[from].area]
  };
  ManipulationGraph(TriangleMesh mesh_O, const fixtures::GripperModel& gripper,
                    const GraphOptions& options);
  void BuildNodes();  // nodes_ and node_links_ from areas_ and links_
  // The object's vertices within the hand's reach of an area, in its (t1, t2, inward normal)
  // coordinates from its contact: what PinchesAround tests.
  std::vector<Eigen::Vector3d> LocalVertices(int area) const;
  int NodeAt(int area, double angle_rad, int tolerance_steps) const;
  // Whether finger 1 can slide straight from one point to another at the hand orientation R_OH:
  // every area on the way free at that angle and on the first one's face.
  bool StraightIsFree(const Eigen::Vector3d& from_O, const Eigen::Vector3d& to_O,
                      const Eigen::Matrix3d& R_OH) const;
  int StepOf(double angle_rad) const;
  // Plan and PlanToRegion: exactly one of desired and region is given.
  InHandPlan Search(const GraspSpec& initial, const GraspSpec* desired,
                    const RegionGoal* region) const;
  // PlanToRegion's goal node among those the walk reached (finite `cost`), or why there is none.
  std::string NearestInRegion(const RegionGoal& region, const std::vector<double>& cost,
                              int* node) const;
  double step_rad() const;

  TriangleMesh mesh_O_;
  TriangleBvh bvh_;
  fixtures::GripperModel gripper_;
  GraphOptions options_;
  std::vector<SurfaceArea> areas_;
  std::vector<std::vector<AreaLink>> links_;  // per area
  std::vector<int> face_area_;                // per face
  std::vector<Node> nodes_;
  std::vector<std::vector<NodeLink>> node_links_;
  std::vector<std::vector<int>> area_nodes_;  // per area: per angle step, its node or -1
};

}  // namespace ihm::planning
