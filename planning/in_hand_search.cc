// The manipulation graph's search (manipulation_graph.h): a walk from the initial grasp to the
// desired one, or to any pinch with both pads in a desired region.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <queue>
#include <tuple>

#include "core/check.h"
#include "core/mesh_query.h"
#include "planning/internal/graph_text.h"
#include "planning/manipulation_graph.h"

namespace ihm::planning {
namespace {

using internal::kRayStart_m;
using internal::Mm;

constexpr double kTurnPenalty_rad =
    0.2;  // what one more rotation costs in the plan, beyond its angle
// The last move lays the pads on the desired hand's closing axis when it is within this of the
// surface's: a scan's face leans a few degrees off the one a robot's pads recorded (the paper's
// gelatin box 3°), and H_d is the robot's.
constexpr double kMaxFinalTilt_rad = 5.0 * M_PI / 180.0;

// Region goals are told apart by how far their pads lie outside the region to this resolution.
constexpr double kRegionResolution_m = 0.001;

double Wrap(double angle) { return std::remainder(angle, 2.0 * M_PI); }

struct GraspEnd {
  Pose X_OH;
  Eigen::Vector3d contact_O;  // finger 1's
};

// Finger 1's contact of a grasp: the listed contact on the hand's −z side, else where the
// hand's closing axis enters the surface.
std::optional<GraspEnd> ResolveGrasp(const GraspSpec& grasp, const TriangleMesh& mesh,
                                     const TriangleBvh& bvh, double reach_m) {
  if (!grasp.X_OH) return std::nullopt;
  const Pose& X_OH = *grasp.X_OH;
  const Eigen::Vector3d z = X_OH.rotation() * Eigen::Vector3d::UnitZ();
  if (!grasp.contacts_O.empty()) {
    const Pose X_HO = X_OH.inverse();
    const auto lowest = std::min_element(
        grasp.contacts_O.begin(), grasp.contacts_O.end(),
        [&](const auto& a, const auto& b) { return (X_HO * a).z() < (X_HO * b).z(); });
    return GraspEnd{X_OH, *lowest};
  }
  const auto hit = bvh.FirstHit(mesh, X_OH.translation() - reach_m * z, z);
  if (!hit) return std::nullopt;
  return GraspEnd{X_OH, X_OH.translation() + (hit->t - reach_m) * z};
}

}  // namespace

bool ManipulationGraph::StraightIsFree(const Eigen::Vector3d& from_O, const Eigen::Vector3d& to_O,
                                       const Eigen::Matrix3d& R_OH) const {
  const Eigen::Vector3d z = R_OH.col(2);
  const int first = AreaAt(from_O, z);
  if (first < 0) return false;
  const double length = (to_O - from_O).norm();
  const int samples = static_cast<int>(std::ceil(length / (options_.area_size_m / 2)));
  const double cos_edge = std::cos(options_.edge_normal_deg * kDeg);
  // Each point on the way needs an area within an area's size, on the first one's face,
  // free at the hand's angle (a step either way allowed: the angles are the graph's resolution).
  const int n = options_.angle_steps;
  const auto free_at = [&](int a) {
    const int step = StepOf(AngleAt(a, R_OH));
    const auto& free = areas_[a].angle_free;
    return areas_[a].width_m > 0.0 &&
           (free[step] || free[(step + 1) % n] || free[(step + n - 1) % n]);
  };
  for (int i = 1; i < samples; ++i) {
    const Eigen::Vector3d p = from_O + (to_O - from_O) * (static_cast<double>(i) / samples);
    bool passes = false;
    for (int a = 0; a < static_cast<int>(areas_.size()) && !passes; ++a) {
      passes = (areas_[a].contact_O - p).norm() <= options_.area_size_m &&
               areas_[a].normal_O.dot(areas_[first].normal_O) >= cos_edge &&
               -areas_[a].normal_O.dot(z) > 0.0 && free_at(a);
    }
    if (!passes) return false;
  }
  return true;
}

std::string ManipulationGraph::NearestInRegion(const RegionGoal& region,
                                               const std::vector<double>& cost, int* node) const {
  // Of the pinches the walk reaches, the one whose farther pad lies least outside the region, to
  // a millimetre, then the shortest walk.
  std::vector<double> outside(areas_.size(), -1.0);  // per area: its farther pad's
  double best_outside = INFINITY;
  double best_cost = INFINITY;
  for (std::size_t v = 0; v < nodes_.size(); ++v) {
    if (!std::isfinite(cost[v])) continue;
    const int a = nodes_[v].area;
    if (outside[a] < 0.0) {
      outside[a] =
          std::max(region.Outside(areas_[a].contact_O), region.Outside(areas_[a].opposite_O));
    }
    const double o = std::floor(outside[a] / kRegionResolution_m) * kRegionResolution_m;
    if (o < best_outside || (o == best_outside && cost[v] < best_cost)) {
      best_outside = o;
      best_cost = cost[v];
      *node = static_cast<int>(v);
    }
  }
  if (best_outside <= options_.area_size_m / 4) return "";
  return "no walk over the surface reaches the desired region: of the pinches it reaches, the "
         "nearest has a pad " +
         Mm(best_outside) +
         " outside it (a pinch that stays on the same pair of faces cannot cross an edge)";
}

InHandPlan ManipulationGraph::Plan(const GraspSpec& initial, const GraspSpec& desired) const {
  return Search(initial, &desired, nullptr);
}

InHandPlan ManipulationGraph::PlanToRegion(const GraspSpec& initial,
                                           const RegionGoal& region) const {
  return Search(initial, nullptr, &region);
}

InHandPlan ManipulationGraph::Search(const GraspSpec& initial, const GraspSpec* desired,
                                     const RegionGoal* region) const {
  IHM_DEMAND((desired == nullptr) != (region == nullptr));
  const auto started = std::chrono::steady_clock::now();
  InHandPlan plan;
  const auto finish = [&](std::string reason) {
    plan.reason = std::move(reason);
    plan.found = plan.reason.empty();
    plan.plan_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return plan;
  };
  const double reach = gripper_.max_width_m;
  const std::optional<GraspEnd> start = ResolveGrasp(initial, mesh_O_, bvh_, reach);
  const GraspSpec no_grasp;
  const std::optional<GraspEnd> goal =
      desired ? ResolveGrasp(*desired, mesh_O_, bvh_, reach) : std::nullopt;
  for (const auto& [grasp, end, which] :
       {std::tuple{&initial, &start, "initial"},
        std::tuple{desired ? desired : &no_grasp, &goal, "desired"}}) {
    if (grasp == &no_grasp) continue;  // a region: any pinch in it will do
    if (!grasp->X_OH)
      return finish(std::string("the ") + which +
                    " grasp has no hand pose (the planner needs H_i, and H_d or a desired region)");
    if (!*end) return finish(std::string("the ") + which + " hand's closing axis meets no surface");
  }

  // Where each grasp sits on the graph.
  struct End {
    int area = -1, node = -1;
    double angle = 0.0;
  };
  const auto locate = [&](const GraspEnd& g, const char* which, End* end) -> std::string {
    const Eigen::Matrix3d R = g.X_OH.rotation().toRotationMatrix();
    const int nearest = AreaAt(g.contact_O, R.col(2));
    if (nearest < 0) return std::string("no surface area faces the ") + which + " grasp's finger 1";
    // The grasp lies between area centres: when the nearest area cannot hold it (near an edge or
    // a rim, millimetres decide), a neighbour within an area's size on the same face may.
    const double cos_edge = std::cos(options_.edge_normal_deg * kDeg);
    std::vector<std::pair<double, int>> candidates = {{0.0, nearest}};
    for (int a = 0; a < static_cast<int>(areas_.size()); ++a) {
      const double d = (areas_[a].contact_O - g.contact_O).norm();
      if (a != nearest && d <= options_.area_size_m &&
          areas_[a].normal_O.dot(areas_[nearest].normal_O) >= cos_edge) {
        candidates.push_back({d, a});
      }
    }
    std::sort(candidates.begin() + 1, candidates.end());
    for (const auto& [d, a] : candidates) {
      if (areas_[a].width_m <= 0.0) continue;
      const double angle = AngleAt(a, R);
      const int node = NodeAt(a, angle, 1);
      if (node < 0) continue;
      *end = End{a, node, angle};
      return "";
    }
    // Why not, as the nearest area sees it.
    if (areas_[nearest].width_m <= 0.0) {
      return std::string("the ") + which + " grasp is no pinch this gripper can make (" +
             gripper_.preset + ": the object there is not within its " + Mm(gripper_.max_width_m) +
             " stroke less " + Mm(options_.clearance_m) +
             " clearance, or its far side is outside the friction cone)";
    }
    std::vector<std::string> why;
    PinchesAround(LocalVertices(nearest), gripper_, options_, &why);
    return std::string("the ") + which +
           " grasp cannot be made at its angle on the graph's area: " +
           why[StepOf(AngleAt(nearest, R))];
  };
  End from, to;
  if (std::string why = locate(*start, "initial", &from); !why.empty()) return finish(why);
  if (goal) {
    if (std::string why = locate(*goal, "desired", &to); !why.empty()) return finish(why);
  }

  // Dijkstra over nodes, by the distance finger 1 travels.
  std::vector<double> cost(nodes_.size(), INFINITY);
  std::vector<int> previous(nodes_.size(), -1), via(nodes_.size(), -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  cost[from.node] = 0.0;
  open.push({0.0, from.node});
  while (!open.empty()) {
    const auto [c, u] = open.top();
    open.pop();
    if (c > cost[u]) continue;
    if (goal && u == to.node) break;
    for (const NodeLink& link : node_links_[u]) {
      const double next = c + links_[nodes_[u].area][link.area_link].distance_m +
                          1e-4;  // + a hop: fewer moves on a tie
      if (next < cost[link.to]) {
        cost[link.to] = next;
        previous[link.to] = u;
        via[link.to] = link.area_link;
        open.push({next, link.to});
      }
    }
  }
  if (region) {
    if (std::string why = NearestInRegion(*region, cost, &to.node); !why.empty())
      return finish(why);
    to.area = nodes_[to.node].area;
  }
  if (!std::isfinite(cost[to.node])) {
    return finish("no walk over the surface joins the initial grasp (area " +
                  std::to_string(from.area) + ") to the desired one (area " +
                  std::to_string(to.area) +
                  "); a pinch that stays on the same pair of faces cannot cross an edge, and the "
                  "hand must clear the object on the way");
  }
  std::vector<int> path = {to.node};
  while (path.back() != from.node) path.push_back(previous[path.back()]);
  std::reverse(path.begin(), path.end());

  // The angles along the path: a dynamic programme over each node's exit step, least total
  // rotation (plus kTurnPenalty_rad per rotation, so that one turn beats several small ones).
  const int n = options_.angle_steps;
  const auto position_in = [&](const Node& node, double angle) {  // continuous steps into the run
    return std::fmod(std::fmod(angle / step_rad() - node.first_step + 0.5, n) + n, n) - 0.5;
  };
  const auto turn_within = [&](const Node& node, double from_angle, double to_angle) {
    if (node.length == n) return Wrap(to_angle - from_angle);
    return (position_in(node, to_angle) - position_in(node, from_angle)) * step_rad();
  };
  const auto turn_cost = [&](const Node& node, double from_angle, int to_step) {
    if (StepOf(from_angle) == to_step) return 0.0;
    return std::abs(turn_within(node, from_angle, to_step * step_rad())) + kTurnPenalty_rad;
  };
  const std::size_t moves = path.size() - 1;
  std::vector<const AreaLink*> link_of(moves);
  std::vector<int> offset_of(moves);
  for (std::size_t j = 0; j < moves; ++j) {
    link_of[j] = &links_[nodes_[path[j]].area][via[path[j + 1]]];
    offset_of[j] = static_cast<int>(std::lround(link_of[j]->angle_offset_rad / step_rad()));
  }
  std::vector<std::vector<double>> best(moves, std::vector<double>(n, INFINITY));
  std::vector<std::vector<int>> came_from(moves, std::vector<int>(n, -1));
  for (std::size_t j = 0; j < moves; ++j) {
    const Node& u = nodes_[path[j]];
    const Node& v = nodes_[path[j + 1]];
    for (int exit = 0; exit < n; ++exit) {
      if (!u.Holds(exit, n) || !v.Holds(exit + offset_of[j], n)) continue;
      if (j == 0) {
        best[j][exit] = turn_cost(u, from.angle, exit);
        continue;
      }
      for (int before = 0; before < n; ++before) {
        if (!std::isfinite(best[j - 1][before])) continue;
        const double c =
            best[j - 1][before] + turn_cost(u, (before + offset_of[j - 1]) * step_rad(), exit);
        if (c < best[j][exit]) {
          best[j][exit] = c;
          came_from[j][exit] = before;
        }
      }
    }
  }
  std::vector<int> exit_step(moves, -1);
  if (moves > 0) {
    double least = INFINITY;
    for (int exit = 0; exit < n; ++exit) {
      if (!std::isfinite(best[moves - 1][exit])) continue;
      // To a region, the hand keeps the angle it arrives at.
      const double c =
          best[moves - 1][exit] +
          (goal ? std::abs(turn_within(nodes_[path.back()],
                                       (exit + offset_of[moves - 1]) * step_rad(), to.angle))
                : 0.0);
      if (c < least) {
        least = c;
        exit_step[moves - 1] = exit;
      }
    }
    IHM_DEMAND(exit_step[moves - 1] >= 0);  // every node link passes some step
    for (std::size_t j = moves - 1; j > 0; --j) exit_step[j - 1] = came_from[j][exit_step[j]];
  }

  // Replay it: the hand pose after every move.
  std::vector<InHandStep> raw;
  Eigen::Matrix3d R = start->X_OH.rotation().toRotationMatrix();
  Eigen::Vector3d contacts[2] = {start->contact_O,
                                 start->X_OH.translation() * 2.0 - start->contact_O};
  Eigen::Vector3d s = start->X_OH.translation();
  double angle = from.angle;
  const auto rotate = [&](double by) {
    if (std::abs(by) < 1e-12) return;
    R = R * Eigen::AngleAxisd(by, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    angle += by;
    raw.push_back({InHandStep::Kind::kRotate,
                   by,
                   Eigen::Vector3d::Zero(),
                   Pose(s, Eigen::Quaterniond(R)),
                   {contacts[0], contacts[1]}});
  };
  const auto translate = [&](const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                             const Eigen::Matrix3d& transport) {
    const Eigen::Vector3d s_next = 0.5 * (p1 + p2);
    R = transport * R;
    contacts[0] = p1;
    contacts[1] = p2;
    raw.push_back({InHandStep::Kind::kTranslate,
                   0.0,
                   s_next - s,
                   Pose(s_next, Eigen::Quaterniond(R)),
                   {p1, p2}});
    s = s_next;
  };
  for (std::size_t j = 0; j < moves; ++j) {
    const Node& u = nodes_[path[j]];
    // The continuous angle drifts from the programme's steps by the links' rounding: a drift of
    // one step that still passes is no reason to turn.
    const int now = StepOf(angle), planned = exit_step[j];
    const int apart = std::min((now - planned + n) % n, (planned - now + n) % n);
    const bool passes = u.Holds(now, n) && nodes_[path[j + 1]].Holds(now + offset_of[j], n);
    if (apart > 1 || (apart == 1 && !passes)) rotate(turn_within(u, angle, planned * step_rad()));
    const SurfaceArea& A = areas_[u.area];
    const SurfaceArea& B = areas_[nodes_[path[j + 1]].area];
    translate(B.contact_O, B.opposite_O,
              Eigen::Quaterniond::FromTwoVectors(-A.normal_O, -B.normal_O).toRotationMatrix());
    angle += link_of[j]->angle_offset_rad;
  }
  // Into the desired contact itself, the closing axis onto the desired one (kMaxFinalTilt_rad),
  // then the desired angle exactly, not the graph's step. A region's pinch is its area's.
  if (goal) {
    const SurfaceArea& G = areas_[to.area];
    SurfacePoint nearest;
    nearest.distance = INFINITY;
    for (int f : G.faces) {
      const auto& face = mesh_O_.faces[f];
      const Eigen::Vector3d q =
          ClosestPointOnTriangle(goal->contact_O, mesh_O_.vertices[face[0]],
                                 mesh_O_.vertices[face[1]], mesh_O_.vertices[face[2]]);
      if ((q - goal->contact_O).norm() < nearest.distance)
        nearest = {q, f, (q - goal->contact_O).norm()};
    }
    const Eigen::Matrix3d R_d = goal->X_OH.rotation().toRotationMatrix();
    Eigen::Matrix3d tilt = Eigen::Matrix3d::Identity();
    if (std::acos(std::clamp(R.col(2).dot(R_d.col(2)), -1.0, 1.0)) <= kMaxFinalTilt_rad)
      tilt = Eigen::Quaterniond::FromTwoVectors(R.col(2), R_d.col(2)).toRotationMatrix();
    const Eigen::Vector3d z = tilt * R.col(2);
    const auto hit = bvh_.FirstHit(mesh_O_, nearest.point + kRayStart_m * z, z);
    const Eigen::Vector3d p2 = hit ? Eigen::Vector3d(nearest.point + (kRayStart_m + hit->t) * z)
                                   : Eigen::Vector3d(nearest.point + G.opposite_O - G.contact_O);
    if ((0.5 * (nearest.point + p2) - s).norm() > 1e-6 || !tilt.isIdentity(1e-12))
      translate(nearest.point, p2, tilt);
    const Eigen::Matrix3d left = R.transpose() * R_d;  // about z alone once tilted
    rotate(turn_within(nodes_[to.node], angle, angle + std::atan2(left(1, 0), left(0, 0))));
  }

  // Merge: rotations in a row into one; translations in a row into one straight translation
  // when the straight line keeps finger 1 on free areas of one face, else into runs whose
  // contacts stay within half an area of their chord.
  for (std::size_t i = 0; i < raw.size();) {
    std::size_t j = i + 1;
    while (j < raw.size() && raw[j].kind == raw[i].kind) ++j;
    const Eigen::Vector3d before = i == 0 ? start->contact_O : raw[i - 1].contacts_after_O[0];
    if (raw[i].kind == InHandStep::Kind::kRotate) {
      InHandStep merged = raw[j - 1];
      merged.angle_rad = 0.0;
      for (std::size_t k = i; k < j; ++k) merged.angle_rad += raw[k].angle_rad;
      if (std::abs(merged.angle_rad) > 1e-9) plan.steps.push_back(merged);
    } else if (StraightIsFree(before, raw[j - 1].contacts_after_O[0],
                              raw[i].X_OH_after.rotation().toRotationMatrix())) {
      InHandStep merged = raw[j - 1];
      merged.displacement_O = Eigen::Vector3d::Zero();
      for (std::size_t k = i; k < j; ++k) merged.displacement_O += raw[k].displacement_O;
      plan.steps.push_back(merged);
    } else {
      for (std::size_t k = i; k < j;) {
        InHandStep merged = raw[k];
        const Eigen::Vector3d a = k == i ? before : raw[k - 1].contacts_after_O[0];
        std::size_t m = k + 1;
        for (; m < j; ++m) {
          const Eigen::Vector3d b = raw[m].contacts_after_O[0];
          bool straight = true;
          for (std::size_t q = k; q < m; ++q) {
            const Eigen::Vector3d p = raw[q].contacts_after_O[0];
            const double t =
                std::clamp((p - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-18), 0.0, 1.0);
            straight = straight && (a + t * (b - a) - p).norm() <= options_.area_size_m / 2;
          }
          if (!straight) break;
          merged.displacement_O += raw[m].displacement_O;
          merged.X_OH_after = raw[m].X_OH_after;
          merged.contacts_after_O[0] = raw[m].contacts_after_O[0];
          merged.contacts_after_O[1] = raw[m].contacts_after_O[1];
        }
        plan.steps.push_back(merged);
        k = m;
      }
    }
    i = j;
  }
  plan.X_OH_final = Pose(s, Eigen::Quaterniond(R));
  plan.contacts_final_O[0] = contacts[0];
  plan.contacts_final_O[1] = contacts[1];
  for (int node : path) plan.areas.push_back(nodes_[node].area);
  plan.areas.erase(std::unique(plan.areas.begin(), plan.areas.end()), plan.areas.end());
  return finish("");
}

}  // namespace ihm::planning
