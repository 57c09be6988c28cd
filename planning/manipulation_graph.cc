#include "planning/manipulation_graph.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "core/check.h"
#include "core/input_error.h"
#include "core/internal/json_node.h"
#include "core/mesh_query.h"
#include "core/sha256.h"
#include "planning/internal/graph_text.h"

namespace ihm::planning {
namespace {

constexpr const char* kGraphFormat = "ihmbench.dmg/1";
using internal::kRayStart_m;
using internal::Mm;

// Faces sharing an edge, by welded vertex index.
std::vector<std::vector<int>> FaceNeighbours(const TriangleMesh& mesh) {
  std::unordered_map<std::uint64_t, std::vector<int>> by_edge;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t a = mesh.faces[f][k], b = mesh.faces[f][(k + 1) % 3];
      by_edge[std::min(a, b) << 32 | std::max(a, b)].push_back(f);
    }
  }
  std::vector<std::vector<int>> neighbours(mesh.faces.size());
  for (const auto& [edge, faces] : by_edge) {
    for (int f : faces) {
      for (int g : faces) {
        if (f != g) neighbours[f].push_back(g);
      }
    }
  }
  for (auto& n : neighbours) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  return neighbours;
}

// How far the hand reaches from its origin (the pads' midpoint) at width w: a sphere that holds
// the palm and both fingers.
double HandReach(const fixtures::GripperModel& g, double width_m) {
  const double back = g.pad_size_m.x() / 2 - g.finger_length_m;
  const Eigen::Vector3d palm_corner(back - g.palm_size_m.x(), g.palm_size_m.y() / 2,
                                    g.palm_size_m.z() / 2);
  const Eigen::Vector3d finger_corner(back, g.pad_size_m.y() / 2, width_m / 2 + g.pad_size_m.z());
  return std::max(palm_corner.norm(), finger_corner.norm());
}

}  // namespace

std::vector<std::optional<Pinch>> PinchesAround(const std::vector<Eigen::Vector3d>& local,
                                                const fixtures::GripperModel& g,
                                                const GraphOptions& options,
                                                std::vector<std::string>* why) {
  const int n = options.angle_steps;
  const double step = 2.0 * M_PI / n;
  const double front = g.pad_size_m.x() / 2, back = front - g.finger_length_m,
               half_pad = g.pad_size_m.y() / 2;
  // The hand at angle φ sees a vertex at polar (r, α) at angle α − φ. The fingers close until they
  // touch whatever lies between them along their whole span: per angle, the lowest and highest
  // vertex in the span. A vertex can be in the span only near α − φ = 0 or π, within
  // asin(half_pad / r): visit just those angles, then test exactly.
  std::vector<double> low(n, INFINITY), high(n, -INFINITY), cos_k(n), sin_k(n);
  for (int k = 0; k < n; ++k) {
    cos_k[k] = std::cos(k * step);
    sin_k[k] = std::sin(k * step);
  }
  const auto in_span = [&](const Eigen::Vector3d& p, int k) {
    const double x = cos_k[k] * p.x() + sin_k[k] * p.y(), y = -sin_k[k] * p.x() + cos_k[k] * p.y();
    return x > back && x < front && std::abs(y) < half_pad;
  };
  const double span_reach = std::max(front, -back) + half_pad;
  for (const auto& p : local) {
    const double r2 = p.x() * p.x() + p.y() * p.y();
    if (r2 >= span_reach * span_reach) continue;
    const double r = std::sqrt(r2), alpha = std::atan2(p.y(), p.x());
    const auto visit = [&](double centre, double half_width) {
      const int first = static_cast<int>(std::ceil((centre - half_width) / step));
      const int last = static_cast<int>(std::floor((centre + half_width) / step));
      for (int k = first; k <= last && k < first + n; ++k) {
        const int bin = (k % n + n) % n;
        if (!in_span(p, bin)) continue;
        low[bin] = std::min(low[bin], p.z());
        high[bin] = std::max(high[bin], p.z());
      }
    };
    if (r <= half_pad) {
      visit(0.0, M_PI);  // within every orientation's span across
      continue;
    }
    const double half_width = std::asin(half_pad / r) + 1e-9;
    if (r < front + half_pad) visit(alpha, half_width);         // ahead of the origin, along x
    if (r < -back + half_pad) visit(alpha - M_PI, half_width);  // behind it
  }
  std::vector<std::optional<Pinch>> pinches(n);
  if (why) why->assign(n, "");
  const auto blocked = [&](int k, const std::string& reason) {
    if (why) (*why)[k] = reason;
  };
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(low[k])) {
      blocked(k, "no surface between the pads");
      continue;
    }
    if (low[k] < -options.seat_tolerance_m) {
      blocked(k, "finger 1 would seat on surface " + Mm(-low[k]) +
                     " proud of the contact (a bump or rim under the finger; at most " +
                     Mm(options.seat_tolerance_m) + ")");
      continue;
    }
    Pinch pinch;
    pinch.finger1_z = std::min(low[k], 0.0);
    pinch.width_m = high[k] - pinch.finger1_z;
    if (pinch.width_m < options.min_width_m ||
        pinch.width_m + options.clearance_m > g.max_width_m) {
      blocked(k, "the pads close at " + Mm(pinch.width_m) +
                     ", outside the stroke less clearance (" +
                     Mm(g.max_width_m - options.clearance_m) + ")");
      continue;
    }
    // The palm, behind the fingers, centred between the pads.
    const double c = cos_k[k], s = sin_k[k], middle = pinch.finger1_z + pinch.width_m / 2;
    const bool palm_hits = std::any_of(local.begin(), local.end(), [&](const Eigen::Vector3d& p) {
      if (std::abs(p.z() - middle) >= g.palm_size_m.z() / 2) return false;
      const double x = c * p.x() + s * p.y();
      if (x >= back || x <= back - g.palm_size_m.x()) return false;
      return std::abs(-s * p.x() + c * p.y()) < g.palm_size_m.y() / 2;
    });
    if (palm_hits) {
      blocked(k, "the palm meets the object");
      continue;
    }
    pinches[k] = pinch;
  }
  return pinches;
}

namespace {

std::string MeshDigest(const TriangleMesh& mesh) {
  Sha256 hash;
  for (const auto& v : mesh.vertices) hash.Update(v.data(), sizeof(double) * 3);
  for (const auto& f : mesh.faces) hash.Update(f.data(), sizeof(int) * 3);
  return hash.HexDigest();
}

Eigen::Vector3d Vec(const nlohmann::ordered_json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

nlohmann::ordered_json OptionsJson(const GraphOptions& o) {
  return {{"area_size_m", o.area_size_m},
          {"area_normal_deg", o.area_normal_deg},
          {"edge_normal_deg", o.edge_normal_deg},
          {"angle_steps", o.angle_steps},
          {"friction", o.friction},
          {"clearance_m", o.clearance_m},
          {"min_width_m", o.min_width_m},
          {"collision_tolerance_m", o.collision_tolerance_m},
          {"seat_tolerance_m", o.seat_tolerance_m}};
}

nlohmann::ordered_json GripperJson(const fixtures::GripperModel& g) {
  return {{"preset", g.preset},
          {"max_width_m", g.max_width_m},
          {"pad_size_m", ihm::internal::Vec3ToJson(g.pad_size_m)},
          {"finger_length_m", g.finger_length_m},
          {"palm_size_m", ihm::internal::Vec3ToJson(g.palm_size_m)}};
}

}  // namespace

ManipulationGraph::ManipulationGraph(TriangleMesh mesh_O, const fixtures::GripperModel& gripper,
                                     const GraphOptions& options)
    : mesh_O_(std::move(mesh_O)), bvh_(mesh_O_), gripper_(gripper), options_(options) {}

double ManipulationGraph::step_rad() const { return 2.0 * M_PI / options_.angle_steps; }

int ManipulationGraph::StepOf(double angle_rad) const {
  const int n = options_.angle_steps;
  return ((static_cast<int>(std::lround(angle_rad / step_rad())) % n) + n) % n;
}

Eigen::Matrix3d ManipulationGraph::HandRotation(int area, double angle_rad) const {
  const SurfaceArea& a = areas_[area];
  const Eigen::Vector3d z = -a.normal_O, t1 = a.tangent_O, t2 = z.cross(t1);
  Eigen::Matrix3d R;
  R.col(0) = std::cos(angle_rad) * t1 + std::sin(angle_rad) * t2;
  R.col(2) = z;
  R.col(1) = z.cross(R.col(0));
  return R;
}

double ManipulationGraph::AngleAt(int area, const Eigen::Matrix3d& R_OH) const {
  const SurfaceArea& a = areas_[area];
  const Eigen::Vector3d t2 = (-a.normal_O).cross(a.tangent_O);
  return std::atan2(R_OH.col(0).dot(t2), R_OH.col(0).dot(a.tangent_O));
}

ManipulationGraph ManipulationGraph::Build(TriangleMesh mesh_O,
                                           const fixtures::GripperModel& gripper,
                                           const GraphOptions& options) {
  IHM_DEMAND(options.angle_steps >= 4 && options.area_size_m > 0.0);
  ManipulationGraph graph(std::move(mesh_O), gripper, options);
  const TriangleMesh& mesh = graph.mesh_O_;
  const int face_count = static_cast<int>(mesh.faces.size());

  // 1. Areas: grow each from the lowest unassigned face over neighbours that lie within half an
  // area of the seed and turn less than area_normal_deg from it.
  std::vector<Eigen::Vector3d> centre(face_count), normal(face_count);
  std::vector<double> face_area(face_count);
  for (int f = 0; f < face_count; ++f) {
    centre[f] = (mesh.vertices[mesh.faces[f][0]] + mesh.vertices[mesh.faces[f][1]] +
                 mesh.vertices[mesh.faces[f][2]]) /
                3.0;
    normal[f] = FaceNormal(mesh, f);
    face_area[f] = FaceArea(mesh, f);
  }
  const std::vector<std::vector<int>> neighbours = FaceNeighbours(mesh);
  graph.face_area_.assign(face_count, -1);
  const double cos_area = std::cos(options.area_normal_deg * kDeg);
  for (int seed = 0; seed < face_count; ++seed) {
    if (graph.face_area_[seed] >= 0 || normal[seed].squaredNorm() < 0.5) continue;
    const int id = static_cast<int>(graph.areas_.size());
    SurfaceArea area;
    std::vector<int> queue = {seed};
    graph.face_area_[seed] = id;
    for (std::size_t i = 0; i < queue.size(); ++i) {
      for (int g : neighbours[queue[i]]) {
        if (graph.face_area_[g] >= 0) continue;
        if ((centre[g] - centre[seed]).norm() > options.area_size_m / 2) continue;
        // Degenerate faces (no normal) join whichever area reaches them first.
        if (normal[g].squaredNorm() > 0.5 && normal[g].dot(normal[seed]) < cos_area) continue;
        graph.face_area_[g] = id;
        queue.push_back(g);
      }
    }
    area.faces = std::move(queue);
    std::sort(area.faces.begin(), area.faces.end());
    graph.areas_.push_back(std::move(area));
  }
  // Degenerate faces no area reached: the area of any neighbour, else none.
  for (int f = 0; f < face_count; ++f) {
    if (graph.face_area_[f] >= 0) continue;
    for (int g : neighbours[f]) {
      if (graph.face_area_[g] >= 0) {
        graph.face_area_[f] = graph.face_area_[g];
        graph.areas_[graph.face_area_[g]].faces.push_back(f);
        break;
      }
    }
  }

  // 2. Each area's contact, normal, tangent, and the pinch from it.
  const double cone_cos = 1.0 / std::sqrt(1.0 + options.friction * options.friction);
  for (SurfaceArea& area : graph.areas_) {
    Eigen::Vector3d weighted_normal = Eigen::Vector3d::Zero(),
                    weighted_centre = Eigen::Vector3d::Zero();
    double total = 0.0;
    for (int f : area.faces) {
      weighted_normal += face_area[f] * normal[f];
      weighted_centre += face_area[f] * centre[f];
      total += face_area[f];
    }
    area.normal_O = weighted_normal.normalized();
    const Eigen::Vector3d centroid = weighted_centre / std::max(total, 1e-300);
    int nearest = area.faces.front();
    for (int f : area.faces) {
      if ((centre[f] - centroid).squaredNorm() < (centre[nearest] - centroid).squaredNorm())
        nearest = f;
    }
    area.contact_O = centre[nearest];
    const Eigen::Vector3d z = -area.normal_O;
    area.tangent_O = z.unitOrthogonal();
    area.angle_free.assign(options.angle_steps, 0);
    const auto hit = graph.bvh_.FirstHit(mesh, area.contact_O + kRayStart_m * z, z);
    if (!hit || normal[hit->face].dot(z) < cone_cos) continue;
    const double width = kRayStart_m + hit->t;
    if (width < options.min_width_m || width + options.clearance_m > gripper.max_width_m) continue;
    area.width_m = width;
    area.opposite_O = area.contact_O + width * z;
    area.opposite_area = graph.face_area_[hit->face];
  }

  // 3. Free angles: at each angle the pads close on the object from both sides (finger 1 must
  // seat on the area's contact, within the scan's noise), the width must fit the stroke, and
  // the palm must clear the object.
  for (int a = 0; a < static_cast<int>(graph.areas_.size()); ++a) {
    SurfaceArea& area = graph.areas_[a];
    if (area.width_m <= 0.0) continue;
    const std::vector<std::optional<Pinch>> pinches =
        PinchesAround(graph.LocalVertices(a), gripper, options);
    for (int k = 0; k < options.angle_steps; ++k) area.angle_free[k] = pinches[k].has_value();
  }

  // 4. Links: neighbouring areas on one face (normals within edge_normal_deg) whose pinches both
  // fit, with finger 2 staying on one face too.
  std::vector<std::set<int>> adjacent(graph.areas_.size());
  for (int f = 0; f < face_count; ++f) {
    for (int g : neighbours[f]) {
      const int a = graph.face_area_[f], b = graph.face_area_[g];
      if (a >= 0 && b >= 0 && a != b) adjacent[a].insert(b);
    }
  }
  const double cos_edge = std::cos(options.edge_normal_deg * kDeg);
  graph.links_.assign(graph.areas_.size(), {});
  for (int a = 0; a < static_cast<int>(graph.areas_.size()); ++a) {
    const SurfaceArea& A = graph.areas_[a];
    if (A.width_m <= 0.0) continue;
    for (int b : adjacent[a]) {
      const SurfaceArea& B = graph.areas_[b];
      if (B.width_m <= 0.0 || A.normal_O.dot(B.normal_O) < cos_edge) continue;
      // Finger 2 slides about as far as finger 1, over one face.
      const double finger1_moves = (B.contact_O - A.contact_O).norm();
      if ((B.opposite_O - A.opposite_O).norm() > finger1_moves + options.area_size_m) continue;
      if (graph.areas_[A.opposite_area].normal_O.dot(graph.areas_[B.opposite_area].normal_O) <
          cos_edge)
        continue;
      const Eigen::Vector3d x =
          Eigen::Quaterniond::FromTwoVectors(-A.normal_O, -B.normal_O) * A.tangent_O;
      const Eigen::Vector3d t2_B = (-B.normal_O).cross(B.tangent_O);
      graph.links_[a].push_back(
          {b, std::atan2(x.dot(t2_B), x.dot(B.tangent_O)), (B.contact_O - A.contact_O).norm()});
    }
  }
  graph.BuildNodes();
  return graph;
}

std::vector<Eigen::Vector3d> ManipulationGraph::LocalVertices(int area_index) const {
  const SurfaceArea& area = areas_[area_index];
  const Eigen::Vector3d z = -area.normal_O, t2 = z.cross(area.tangent_O);
  const Eigen::Vector3d centre = area.contact_O + 0.5 * gripper_.max_width_m * z;
  const double reach = HandReach(gripper_, gripper_.max_width_m) + options_.collision_tolerance_m;
  std::vector<Eigen::Vector3d> local;
  for (const auto& v : mesh_O_.vertices) {
    if ((v - centre).squaredNorm() > reach * reach) continue;
    const Eigen::Vector3d d = v - area.contact_O;
    local.emplace_back(d.dot(area.tangent_O), d.dot(t2), d.dot(z));
  }
  return local;
}

void ManipulationGraph::BuildNodes() {
  const int n = options_.angle_steps;
  nodes_.clear();
  area_nodes_.assign(areas_.size(), std::vector<int>(n, -1));
  for (int a = 0; a < static_cast<int>(areas_.size()); ++a) {
    const std::vector<char>& free = areas_[a].angle_free;
    if (std::find(free.begin(), free.end(), 0) == free.end()) {
      if (areas_[a].width_m <= 0.0) continue;
      nodes_.push_back({a, 0, n});
      std::fill(area_nodes_[a].begin(), area_nodes_[a].end(), static_cast<int>(nodes_.size()) - 1);
      continue;
    }
    // Runs start after a blocked step; start the scan at one so that a run wrapping past step 0 is
    // one run.
    const int blocked = static_cast<int>(std::find(free.begin(), free.end(), 0) - free.begin());
    for (int i = 1; i <= n; ++i) {
      const int k = (blocked + i) % n;
      if (!free[k]) continue;
      const int previous = (k + n - 1) % n;
      if (free[previous]) {
        const int node = area_nodes_[a][previous];
        area_nodes_[a][k] = node;
        ++nodes_[node].length;
      } else {
        nodes_.push_back({a, k, 1});
        area_nodes_[a][k] = static_cast<int>(nodes_.size()) - 1;
      }
    }
  }
  node_links_.assign(nodes_.size(), {});
  for (int u = 0; u < static_cast<int>(nodes_.size()); ++u) {
    const Node& node = nodes_[u];
    for (int l = 0; l < static_cast<int>(links_[node.area].size()); ++l) {
      const AreaLink& link = links_[node.area][l];
      const int offset = static_cast<int>(std::lround(link.angle_offset_rad / step_rad()));
      std::set<int> reached;
      for (int i = 0; i < node.length; ++i) {
        const int v = area_nodes_[link.to][((node.first_step + i + offset) % n + n) % n];
        if (v >= 0) reached.insert(v);
      }
      for (int v : reached) node_links_[u].push_back({v, l});
    }
  }
}

int ManipulationGraph::AreaAt(const Eigen::Vector3d& p_O, const Eigen::Vector3d& z_O) const {
  int best = -1;
  double best_d2 = INFINITY;
  for (int a = 0; a < static_cast<int>(areas_.size()); ++a) {
    if (-areas_[a].normal_O.dot(z_O) < std::cos(45.0 * kDeg)) continue;  // finger 1 must face it
    const double d2 = (areas_[a].contact_O - p_O).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = a;
    }
  }
  return best;
}

int ManipulationGraph::NodeAt(int area, double angle_rad, int tolerance_steps) const {
  const int n = options_.angle_steps, step = StepOf(angle_rad);
  for (int d = 0; d <= tolerance_steps; ++d) {
    for (int s : {step + d, step - d}) {
      const int node = area_nodes_[area][(s % n + n) % n];
      if (node >= 0) return node;
    }
  }
  return -1;
}

void ManipulationGraph::Save(const std::filesystem::path& file) const {
  nlohmann::ordered_json j;
  j["format"] = kGraphFormat;
  j["mesh_digest"] = MeshDigest(mesh_O_);
  j["options"] = OptionsJson(options_);
  j["gripper"] = GripperJson(gripper_);
  nlohmann::ordered_json areas = nlohmann::ordered_json::array();
  for (std::size_t a = 0; a < areas_.size(); ++a) {
    const SurfaceArea& area = areas_[a];
    std::string free(area.angle_free.size(), '0');
    for (std::size_t k = 0; k < free.size(); ++k) free[k] = area.angle_free[k] ? '1' : '0';
    nlohmann::ordered_json links = nlohmann::ordered_json::array();
    for (const AreaLink& l : links_[a]) links.push_back({l.to, l.angle_offset_rad, l.distance_m});
    areas.push_back({{"faces", area.faces},
                     {"contact", ihm::internal::Vec3ToJson(area.contact_O)},
                     {"normal", ihm::internal::Vec3ToJson(area.normal_O)},
                     {"tangent", ihm::internal::Vec3ToJson(area.tangent_O)},
                     {"opposite", ihm::internal::Vec3ToJson(area.opposite_O)},
                     {"width_m", area.width_m},
                     {"opposite_area", area.opposite_area},
                     {"free", free},
                     {"links", links}});
  }
  j["areas"] = std::move(areas);
  // Written beside and renamed: a reader (another sweep worker) never sees half a file.
  const std::filesystem::path partial = file.string() + ".partial." + std::to_string(::getpid());
  {
    std::ofstream out(partial);
    out << j.dump() << "\n";
    if (!out) throw InputError(partial.string(), "", "cannot write the manipulation graph");
  }
  std::filesystem::rename(partial, file);
}

ManipulationGraph ManipulationGraph::Load(const std::filesystem::path& file, TriangleMesh mesh_O) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "cannot read the manipulation graph");
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), "", std::string("not JSON: ") + e.what());
  }
  try {
    if (j.at("format") != kGraphFormat)
      throw InputError(file.string(), "format", "expected " + std::string(kGraphFormat));
    if (j.at("mesh_digest") != MeshDigest(mesh_O))
      throw InputError(file.string(), "mesh_digest", "built for another mesh");
    GraphOptions options;
    const auto& o = j.at("options");
    options.area_size_m = o.at("area_size_m");
    options.area_normal_deg = o.at("area_normal_deg");
    options.edge_normal_deg = o.at("edge_normal_deg");
    options.angle_steps = o.at("angle_steps");
    options.friction = o.at("friction");
    options.clearance_m = o.at("clearance_m");
    options.min_width_m = o.at("min_width_m");
    options.collision_tolerance_m = o.at("collision_tolerance_m");
    options.seat_tolerance_m = o.at("seat_tolerance_m");
    fixtures::GripperModel gripper;
    const auto& g = j.at("gripper");
    gripper.preset = g.at("preset");
    gripper.max_width_m = g.at("max_width_m");
    gripper.pad_size_m = Vec(g.at("pad_size_m"));
    gripper.finger_length_m = g.at("finger_length_m");
    gripper.palm_size_m = Vec(g.at("palm_size_m"));
    ManipulationGraph graph(std::move(mesh_O), gripper, options);
    const int face_count = static_cast<int>(graph.mesh_O_.faces.size());
    const int area_count = static_cast<int>(j.at("areas").size());
    graph.face_area_.assign(face_count, -1);
    for (const auto& a : j.at("areas")) {
      SurfaceArea area;
      area.faces = a.at("faces").get<std::vector<int>>();
      area.contact_O = Vec(a.at("contact"));
      area.normal_O = Vec(a.at("normal"));
      area.tangent_O = Vec(a.at("tangent"));
      area.opposite_O = Vec(a.at("opposite"));
      area.width_m = a.at("width_m");
      area.opposite_area = a.at("opposite_area");
      const std::string free = a.at("free");
      if (static_cast<int>(free.size()) != options.angle_steps ||
          area.opposite_area >= area_count) {
        throw InputError(file.string(), "areas", "inconsistent area");
      }
      for (char c : free) area.angle_free.push_back(c == '1');
      std::vector<AreaLink> links;
      for (const auto& l : a.at("links")) {
        links.push_back({l.at(0).get<int>(), l.at(1).get<double>(), l.at(2).get<double>()});
        if (links.back().to < 0 || links.back().to >= area_count)
          throw InputError(file.string(), "links", "no such area");
      }
      for (int f : area.faces) {
        if (f < 0 || f >= face_count) throw InputError(file.string(), "faces", "no such face");
        graph.face_area_[f] = static_cast<int>(graph.areas_.size());
      }
      graph.areas_.push_back(std::move(area));
      graph.links_.push_back(std::move(links));
    }
    graph.BuildNodes();
    return graph;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), "", std::string("malformed manipulation graph: ") + e.what());
  }
}

}  // namespace ihm::planning
