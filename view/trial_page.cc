#include "view/trial_page.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>

#include <nlohmann/json.hpp>

#include "core/input_error.h"
#include "core/mesh_io.h"

namespace ihm::view {
namespace {

using Json = nlohmann::json;

std::string Base64(const void* data, std::size_t size) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const unsigned n = (bytes[i] << 16) | (i + 1 < size ? bytes[i + 1] << 8 : 0) |
                       (i + 2 < size ? bytes[i + 2] : 0);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += i + 1 < size ? kAlphabet[(n >> 6) & 63] : '=';
    out += i + 2 < size ? kAlphabet[n & 63] : '=';
  }
  return out;
}

std::string Base64Floats(const std::vector<float>& values) {
  return Base64(values.data(), values.size() * sizeof(float));
}

// Rounded so that the page stays small: 10 µm and 1e-5 of a quaternion, far below what shows.
double Rounded(double x) { return std::round(x * 1e5) / 1e5; }

Json PoseJson(const Pose& X) {
  const Eigen::Vector3d& p = X.translation();
  const auto q = X.quat_wxyz();
  return Json::array({Rounded(p.x()), Rounded(p.y()), Rounded(p.z()), Rounded(q[0]), Rounded(q[1]),
                      Rounded(q[2]), Rounded(q[3])});
}

std::string ReadBytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A mesh as the page draws it: one position (and uv) per corner, its texture inline.
Json MeshJson(const std::filesystem::path& file) {
  const TexturedMesh textured = LoadTexturedMesh(file);
  std::vector<float> positions, uvs;
  for (std::size_t f = 0; f < textured.mesh.faces.size(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3f p = textured.mesh.vertices[textured.mesh.faces[f][c]].cast<float>();
      positions.insert(positions.end(), {p.x(), p.y(), p.z()});
      if (!textured.face_uv.empty())
        uvs.insert(uvs.end(), {textured.face_uv[f][c].x(), textured.face_uv[f][c].y()});
    }
  }
  Json mesh = {{"position", Base64Floats(positions)}, {"uv", nullptr}, {"texture", nullptr}};
  std::error_code ec;
  if (!uvs.empty() && !textured.texture_file.empty() &&
      textured.texture_file.extension() == ".png" &&
      std::filesystem::is_regular_file(textured.texture_file, ec)) {
    const std::string png = ReadBytes(textured.texture_file);
    mesh["uv"] = Base64Floats(uvs);
    mesh["texture"] = "data:image/png;base64," + Base64(png.data(), png.size());
  }
  return mesh;
}

// A box or cylinder part in its body's frame.
Json PrimitivePartJson(const ShapePart& s) {
  Json part = {{"pose", PoseJson(s.X_BS)}};
  if (s.kind == ShapePart::Kind::kCylinder) {
    part["kind"] = "cylinder";
    part["diameter"] = s.cylinder_diameter_m;
    part["length"] = s.cylinder_length_m;
  } else {
    part["kind"] = "box";
    part["size"] = {s.box_size_m.x(), s.box_size_m.y(), s.box_size_m.z()};
  }
  return part;
}

// The bodies' parts, the meshes they draw (the object's first), and the object's index.
struct SceneShapes {
  Json bodies = Json::array();
  Json meshes = Json::array();
  int object = -1;
};

SceneShapes Shapes(const LogHeader& header, const PageOptions& options,
                   const std::string& log_name) {
  SceneShapes out;
  for (std::size_t b = 0; b < header.bodies.size(); ++b) {
    const LogBody& body = header.bodies[b];
    const std::vector<ShapePart> shapes = ReplayShapes(body, options.object_mesh, options.X_OM);
    const bool is_object = body.role == BodyRole::kObject;
    if (is_object) out.object = static_cast<int>(b);
    Json parts = Json::array();
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      const ShapePart& s = shapes[k];
      Json part = PrimitivePartJson(s);
      if (s.kind == ShapePart::Kind::kMesh) {
        const std::filesystem::path file = ReplayMeshFile(s, log_name);
        std::error_code ec;
        if (!std::filesystem::is_regular_file(file, ec)) {
          throw InputError(
              log_name, "bodies[" + std::to_string(b) + "].shape[" + std::to_string(k) + "].mesh",
              "mesh \"" + file.string() + "\" not found" +
                  (is_object ? " (name the task with --task when the log moved)" : ""));
        }
        part["kind"] = "mesh";
        part["mesh"] = out.meshes.size();
        part["object_mesh"] = is_object && k == 0;
        out.meshes.push_back(MeshJson(file));
      }
      parts.push_back(part);
    }
    Json j = {{"name", body.name},
              {"role", BodyRoleName(body.role)},
              {"hand", body.hand},
              {"parts", parts}};
    if (body.X_WB_fixed) j["fixed"] = PoseJson(*body.X_WB_fixed);
    out.bodies.push_back(j);
  }
  return out;
}

// Every frame's poses (the last step at or before the frame's time; a body a step leaves out
// stays where it was), contacts (point, then the force on the object) and the phase spans.
struct Track {
  Json times = Json::array();
  std::map<std::string, Json> poses;  // per body: 7 numbers a frame
  Json contacts = Json::array();      // per frame: 6 numbers a contact
  Json phases = Json::array();        // [name, t_start_s, t_end_s]
  std::map<int, Json> widths;         // per hand: its gripper's width each frame (m)
};

Track Frames(const LogHeader& header, const std::vector<LogStep>& steps, int fps) {
  Track track;
  std::string object = "object";
  for (const LogBody& b : header.bodies) {
    if (b.role == BodyRole::kObject) object = b.name;
  }
  std::map<std::string, Pose> current;
  std::size_t next = 0;
  const double t0 = steps.front().t_s, t1 = steps.back().t_s;
  const int frames = std::max(1, static_cast<int>(std::floor((t1 - t0) * fps)) + 1);
  for (int i = 0; i < frames; ++i) {
    const double t = t0 + static_cast<double>(i) / fps;
    while (next < steps.size() && steps[next].t_s <= t + 1e-9) {
      for (const auto& [name, pose] : steps[next].X_WB) current[name] = pose;
      ++next;
    }
    const LogStep& step = steps[next == 0 ? 0 : next - 1];
    track.times.push_back(Rounded(t));
    for (const LogBody& b : header.bodies) {
      const auto it = current.find(b.name);
      Json& poses = track.poses[b.name];
      if (it == current.end()) continue;
      for (const auto& x : PoseJson(it->second)) poses.push_back(x);
    }
    Json contacts = Json::array();
    for (const LogContact& c : step.contacts) {
      if (c.a != object && c.b != object) continue;
      const Eigen::Vector3d force = (c.a == object ? 1.0 : -1.0) * c.normal_force_n * c.normal_W;
      for (double x :
           {c.point_W.x(), c.point_W.y(), c.point_W.z(), force.x(), force.y(), force.z()})
        contacts.push_back(Rounded(x));
    }
    track.contacts.push_back(contacts);
    for (const GripperState& g : step.grippers) {
      Json& widths = track.widths[g.hand];
      while (widths.size() + 1 < track.times.size())  // a hand first logged late: closed before
        widths.push_back(0.0);
      widths.push_back(Rounded(g.width_m));
    }
    for (auto& [hand, widths] : track.widths) {  // a step that leaves a hand out: as it was
      if (widths.size() < track.times.size())
        widths.push_back(widths.empty() ? Json(0.0) : widths.back());
    }
  }
  for (const LogStep& s : steps) {
    const std::string name = PhaseName(s.phase);
    if (track.phases.empty() || track.phases.back()[0] != name) {
      track.phases.push_back({name, s.t_s, s.t_s});
    } else {
      track.phases.back()[2] = s.t_s;
    }
  }
  return track;
}

std::string HtmlText(const std::string& text) {
  std::string out;
  for (char c : text)
    out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return out;
}

// Keeps a script from closing the page's <script> element early.
std::string InlineScript(const std::string& js) {
  std::string out = js;
  for (std::size_t at = out.find("</script"); at != std::string::npos;
       at = out.find("</script", at + 2))
    out.replace(at, 2, "<\\/");
  return out;
}

}  // namespace

std::string TrialPageHtml(const LogHeader& header, const std::vector<LogStep>& steps,
                          const TrialOverlays& overlays, const PageOptions& options,
                          const PageScripts& scripts, const std::string& log_name) {
  if (steps.empty()) throw InputError(log_name, "", "the log has no steps to view");
  SceneShapes shapes = Shapes(header, options, log_name);
  Track track = Frames(header, steps, options.fps);
  Json violations = Json::array();
  for (const auto& v : overlays.violations) violations.push_back({v.t_start_s, v.t_end_s, v.label});
  Json widths = Json::object();
  for (const auto& [hand, w] : track.widths) widths[std::to_string(hand)] = w;
  Json fallback = {{"palm", Json::array()},
                   {"finger",
                    {options.fallback_hand.finger_box_m.x(), options.fallback_hand.finger_box_m.y(),
                     options.fallback_hand.finger_box_m.z()}},
                   {"finger_x", options.fallback_hand.finger_centre_x_m}};
  for (const ShapePart& s : options.fallback_hand.palm_H)
    fallback["palm"].push_back(PrimitivePartJson(s));
  Json bodies = shapes.bodies;
  for (Json& b : bodies) {
    if (!b.contains("fixed")) b["poses"] = track.poses[b["name"].get<std::string>()];
  }
  const Json scene = {
      {"title", overlays.title.empty() ? header.task : overlays.title},
      {"log", std::filesystem::path(log_name).filename().string()},
      {"fps", options.fps},
      {"times", track.times},
      {"bodies", bodies},
      {"meshes", shapes.meshes},
      {"object", shapes.object},
      {"regions",
       {{"initial", overlays.initial_region_faces}, {"desired", overlays.desired_region_faces}}},
      {"ghost", overlays.X_OH_desired ? PoseJson(*overlays.X_OH_desired) : Json(nullptr)},
      {"phases", track.phases},
      {"contacts", track.contacts},
      {"violations", violations},
      {"widths", widths},
      {"fallback", fallback},
  };
  std::string html =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + HtmlText(header.task) +
      " — ihmbench view</title></head>\n<body>\n"
      "<!-- three.js (MIT licence, third_party/three/LICENSE) -->\n<script>" +
      InlineScript(scripts.three_js) +
      "</script>\n<script>const ihmScene = " + InlineScript(scene.dump()) + ";</script>\n<script>" +
      InlineScript(scripts.viewer_js) + "</script>\n</body></html>\n";
  return html;
}

}  // namespace ihm::view
