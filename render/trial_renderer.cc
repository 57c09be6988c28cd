#include "render/trial_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "core/input_error.h"
#include "core/mesh.h"
#include "core/mesh_io.h"
#include "render/gl_renderer.h"
#include "render/video_writer.h"

namespace ihm::render {
namespace {

const Eigen::Vector4f kInitialRegionTint(0.92f, 0.08f, 0.08f, 0.7f);  // the paper's Fig. 3: red
const Eigen::Vector4f kDesiredRegionTint(0.08f, 0.30f, 1.00f, 0.7f);  // and blue
const Eigen::Vector4f kBothRegionsTint(0.60f, 0.10f, 0.80f, 0.7f);
const Eigen::Vector4f kObjectColour(0.78f, 0.72f, 0.62f, 1.0f);
const Eigen::Vector4f kPalmColour(0.25f, 0.27f, 0.30f, 1.0f);
const Eigen::Vector4f kFingerColour(0.50f, 0.52f, 0.56f, 1.0f);
const Eigen::Vector4f kSecondHandColour(0.30f, 0.40f, 0.62f, 1.0f);
const Eigen::Vector4f kFixtureColour(0.62f, 0.50f, 0.38f, 1.0f);
const Eigen::Vector4f kGhostColour(0.20f, 0.55f, 1.00f, 0.30f);
const Eigen::Vector4f kContactColour(1.00f, 0.80f, 0.10f, 1.0f);
constexpr float kHandRadius_m = 0.06f;  // a gripper's palm and fingers round its origin, to frame
constexpr float kFrameMargin = 1.2f;    // the framed paths' sphere a fifth inside the image
const Rgb kViolationRed{220, 30, 30};
const Rgb kText{240, 240, 240};

constexpr double kArrowMetresPerNewton = 0.002;  // 10 N draws a 2 cm arrow
constexpr double kArrowMin_m = 0.01, kArrowMax_m = 0.08;
constexpr float kCreaseCos = 0.77f;  // corners sharper than 40° keep the face normal

Eigen::Affine3f ToAffine(const Pose& X) {
  Eigen::Affine3f a = Eigen::Affine3f::Identity();
  a.linear() = X.rotation().toRotationMatrix().cast<float>();
  a.translation() = X.translation().cast<float>();
  return a;
}

Eigen::Vector3f Direction(CameraPreset preset) {
  switch (preset) {
    case CameraPreset::kSide:
      return Eigen::Vector3f(0.15f, -1.0f, 0.4f).normalized();
    case CameraPreset::kTop:
      return Eigen::Vector3f::UnitZ();
    default:
      return Eigen::Vector3f(1.0f, -0.35f, 0.45f).normalized();
  }
}

// How many characters of the 2× font fit in `pixels`.
std::size_t LabelFits(int pixels) {
  std::size_t n = 1;
  while (LabelWidth(std::string(n + 1, 'M')) <= pixels) ++n;
  return n;
}

std::string Fixed(double value, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

}  // namespace

std::optional<CameraPreset> ParseCameraPreset(const std::string& name) {
  if (name == "front") return CameraPreset::kFront;
  if (name == "side") return CameraPreset::kSide;
  if (name == "top") return CameraPreset::kTop;
  if (name == "follow") return CameraPreset::kFollow;
  return std::nullopt;
}

struct TrialRenderer::Impl {
  LogHeader header;
  std::vector<LogStep> steps;
  TrialOverlays overlays;
  RenderOptions options;
  std::string log_name;

  EglContext context;
  GlRenderer gl;
  int cube = -1, cylinder = -1, sphere = -1, cone = -1;

  // One drawable solid of a body, in the body frame.
  struct Part {
    int mesh = -1;
    Eigen::Affine3f X_BM = Eigen::Affine3f::Identity();
    int texture = -1;
  };
  std::map<std::string, std::vector<Part>> parts_of_body;
  // Every body's pose at each step: the last one logged at or before it (a log may leave a body
  // out of steps where it did not move); fixed bodies from the header.
  std::vector<std::map<std::string, Pose>> poses_at_step;
  std::set<int> hands_with_logged_fingers;
  Eigen::Vector3f camera_target_W = Eigen::Vector3f::Zero();
  float camera_distance_m = 0.35f;
  float object_radius_m = 0.0f;  // half its bounding box's diagonal

  Impl(const LogHeader& h, std::vector<LogStep> s, TrialOverlays o, RenderOptions opt,
       std::string name)
      : header(h),
        steps(std::move(s)),
        overlays(std::move(o)),
        options(std::move(opt)),
        log_name(std::move(name)),
        context(options.platform),
        gl(options.width, options.height) {
    if (steps.empty()) throw InputError(log_name, "", "the log has no steps to render");
    cube = gl.AddMesh(UnitCube());
    cylinder = gl.AddMesh(UnitCylinder());
    sphere = gl.AddMesh(UnitSphere());
    cone = gl.AddMesh(UnitCone());
    for (std::size_t b = 0; b < header.bodies.size(); ++b) LoadBody(header.bodies[b], b);
    TrackPoses();
    AimCamera();
  }

  void LoadBody(const LogBody& body, std::size_t index) {
    std::vector<Part>& parts = parts_of_body[body.name];
    const std::vector<ShapePart> shapes = ReplayShapes(body, options.object_mesh, options.X_OM);
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      const ShapePart& shape = shapes[k];
      Part part;
      part.X_BM = ToAffine(shape.X_BS);
      switch (shape.kind) {
        case ShapePart::Kind::kBox:
          part.mesh = cube;
          part.X_BM.scale(shape.box_size_m.cast<float>());
          break;
        case ShapePart::Kind::kCylinder:
          part.mesh = cylinder;
          part.X_BM.scale(Eigen::Vector3f(float(shape.cylinder_diameter_m),
                                          float(shape.cylinder_diameter_m),
                                          float(shape.cylinder_length_m)));
          break;
        case ShapePart::Kind::kMesh: {
          const std::filesystem::path file = ReplayMeshFile(shape, log_name);
          const bool is_object = body.role == BodyRole::kObject && k == 0;
          const std::string field =
              "bodies[" + std::to_string(index) + "].shape[" + std::to_string(k) + "].mesh";
          std::error_code ec;
          if (!std::filesystem::is_regular_file(file, ec)) {
            throw InputError(
                log_name, field,
                "mesh \"" + file.string() + "\" not found" +
                    (is_object ? " (name the task with --task when the log moved)" : ""));
          }
          part.mesh = AddMeshFile(file, is_object, &part.texture);
          break;
        }
      }
      parts.push_back(part);
    }
  }

  // The object's mesh carries the task's regions as a tint on their triangles.
  int AddMeshFile(const std::filesystem::path& file, bool is_object, int* texture) {
    const TexturedMesh textured = LoadTexturedMesh(file);
    const TriangleMesh& mesh = textured.mesh;
    std::vector<Eigen::Vector4f> face_tint(mesh.faces.size(), Eigen::Vector4f::Zero());
    if (is_object) {
      auto mark = [&](const std::vector<int>& faces, const Eigen::Vector4f& tint) {
        for (int f : faces) {
          if (f < 0 || f >= static_cast<int>(mesh.faces.size())) continue;
          face_tint[f] = face_tint[f].w() > 0 && face_tint[f] != tint ? kBothRegionsTint : tint;
        }
      };
      mark(overlays.initial_region_faces, kInitialRegionTint);
      mark(overlays.desired_region_faces, kDesiredRegionTint);
    }
    const std::vector<Eigen::Vector3d> vertex_normals = VertexNormals(mesh);
    MeshData data;
    const bool has_uv = !textured.face_uv.empty();
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      const Eigen::Vector3f face_normal = FaceNormal(mesh, static_cast<int>(f)).cast<float>();
      for (int c = 0; c < 3; ++c) {
        const int v = mesh.faces[f][c];
        data.positions.push_back(mesh.vertices[v].cast<float>());
        const Eigen::Vector3f n = vertex_normals[v].cast<float>();
        data.normals.push_back(n.dot(face_normal) > kCreaseCos ? n : face_normal);
        if (has_uv) data.uv.push_back(textured.face_uv[f][c]);
        data.tint.push_back(face_tint[f]);
      }
    }
    *texture = -1;
    std::error_code ec;
    if (has_uv && !textured.texture_file.empty() &&
        std::filesystem::is_regular_file(textured.texture_file, ec)) {
      *texture = gl.AddTexture(ReadPng(textured.texture_file));
    }
    if (is_object) {
      object_radius_m = float(BoundingBox(mesh).diagonal().norm() / 2);
      camera_distance_m = std::clamp(5.0f * object_radius_m, 0.22f, 1.5f);
    }
    return gl.AddMesh(data);
  }

  void TrackPoses() {
    std::map<std::string, Pose> current;
    for (const LogBody& b : header.bodies) {
      if (b.X_WB_fixed) current[b.name] = *b.X_WB_fixed;
    }
    poses_at_step.reserve(steps.size());
    for (const LogStep& s : steps) {
      for (const auto& [name, pose] : s.X_WB) current[name] = pose;
      poses_at_step.push_back(current);
      for (const auto& [name, pose] : s.X_WB) {
        const LogBody* body = header.FindBody(name);
        if (body != nullptr && body->role == BodyRole::kHand &&
            name.find("finger") != std::string::npos) {
          hands_with_logged_fingers.insert(body->hand);
        }
      }
    }
  }

  // The presets keep the object and hand 0 in view for the whole trial: aimed at the middle of
  // their paths, and far enough back that a sphere round both paths, widened by the object's size
  // and a hand's, fits the narrower field of view with a margin for the labels ("follow" aims at
  // the hand from there).
  void AimCamera() {
    Eigen::AlignedBox3f path;
    const std::string object = ObjectName();
    for (const auto& pose_map : poses_at_step) {
      for (const std::string& name : {object, std::string("hand0/palm")}) {
        if (const auto it = pose_map.find(name); it != pose_map.end())
          path.extend(it->second.translation().cast<float>());
      }
    }
    if (path.isEmpty()) return;
    camera_target_W = path.center();
    const float radius = path.diagonal().norm() / 2 + std::max(object_radius_m, kHandRadius_m);
    const float aspect = float(options.width) / float(options.height);
    const float half_fov_rad = 0.5f * View{}.fov_y_deg * float(M_PI) / 180 * std::min(1.0f, aspect);
    camera_distance_m = std::clamp(
        std::max(camera_distance_m, kFrameMargin * radius / std::sin(half_fov_rad)), 0.22f, 4.0f);
  }

  std::string ObjectName() const {
    for (const LogBody& b : header.bodies) {
      if (b.role == BodyRole::kObject) return b.name;
    }
    return "object";
  }

  std::size_t StepAt(double t_s) const {
    const auto it = std::upper_bound(steps.begin(), steps.end(), t_s,
                                     [](double t, const LogStep& s) { return t < s.t_s; });
    return it == steps.begin() ? 0 : static_cast<std::size_t>(it - steps.begin()) - 1;
  }

  View ViewAt(const std::map<std::string, Pose>& poses) const {
    View view;
    if (options.camera == CameraPreset::kScene) {
      view.eye_W = options.scene_camera.position_W.cast<float>();
      view.target_W = options.scene_camera.target_W.cast<float>();
      view.up_W = options.scene_camera.up_W.cast<float>();
      view.fov_y_deg = float(options.scene_camera.fov_y_deg);
      view.shadow_centre_W = view.target_W;
      view.shadow_half_size_m = std::max(0.6f, (view.eye_W - view.target_W).norm());
      return view;
    }
    Eigen::Vector3f target = camera_target_W;
    if (options.camera == CameraPreset::kFollow) {
      const auto it = poses.find("hand0/palm");
      if (it != poses.end()) target = it->second.translation().cast<float>();
    }
    view.target_W = target;
    view.eye_W = target + camera_distance_m * Direction(options.camera);
    view.up_W =
        options.camera == CameraPreset::kTop ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitZ();
    view.shadow_centre_W = target;
    view.shadow_half_size_m = std::max(0.6f, 1.5f * camera_distance_m);
    return view;
  }

  void AddBodyDraws(const std::string& name, const Pose& X_WB, const Eigen::Vector4f& colour,
                    std::vector<DrawCall>* draws) const {
    const auto it = parts_of_body.find(name);
    if (it == parts_of_body.end()) return;
    const Eigen::Affine3f X_WB_f = ToAffine(X_WB);
    for (const Part& p : it->second) {
      DrawCall d;
      d.mesh = p.mesh;
      d.X_WM = X_WB_f * p.X_BM;
      d.colour = colour;
      d.texture = colour.w() < 1.0f ? -1 : p.texture;
      draws->push_back(d);
    }
  }

  Eigen::Vector4f ColourOf(const LogBody& b) const {
    if (b.role == BodyRole::kObject) return kObjectColour;
    if (b.role == BodyRole::kHand) {
      if (b.hand > 0) return kSecondHandColour;
      return b.name.find("palm") != std::string::npos ? kPalmColour : kFingerColour;
    }
    return kFixtureColour;
  }

  // A hand whose log gives only the palm: the fallback's palm and fingers at the logged width.
  void AddFallbackHand(const LogStep& step, int hand, const Pose& X_WH,
                       const Eigen::Vector4f& palm_colour, const Eigen::Vector4f& finger_colour,
                       std::vector<DrawCall>* draws) const {
    const FallbackHand& f = options.fallback_hand;
    const std::string palm = "hand" + std::to_string(hand) + "/palm";
    const auto shaped = parts_of_body.find(palm);
    if (shaped == parts_of_body.end() || shaped->second.empty()) {
      for (const ShapePart& part : f.palm_H) {
        DrawCall d;
        d.mesh = cube;
        d.X_WM = ToAffine(X_WH * part.X_BS);
        d.X_WM.scale(part.box_size_m.cast<float>());
        d.colour = palm_colour;
        draws->push_back(d);
      }
    }
    double width = 0.0;
    for (const GripperState& g : step.grippers) {
      if (g.hand == hand) width = g.width_m;
    }
    for (double sign : {-1.0, 1.0}) {
      DrawCall d;
      d.mesh = cube;
      d.X_WM =
          ToAffine(X_WH * Pose::FromTranslation({f.finger_centre_x_m, 0,
                                                 sign * (width / 2 + f.finger_box_m.z() / 2)}));
      d.X_WM.scale(f.finger_box_m.cast<float>());
      d.colour = finger_colour;
      draws->push_back(d);
    }
  }

  void AddGhost(const std::map<std::string, Pose>& poses, const LogStep& step,
                std::vector<DrawCall>* draws) const {
    const auto object = poses.find(ObjectName());
    const auto palm = poses.find("hand0/palm");
    if (!overlays.X_OH_desired || object == poses.end()) return;
    const Pose X_WH_desired = object->second * *overlays.X_OH_desired;
    // The hand as it is now, each part moved by the same transform that takes H to H_d.
    const Pose X_WH_now = palm != poses.end() ? palm->second : X_WH_desired;
    const Pose move = X_WH_desired * X_WH_now.inverse();
    bool fingers_drawn = false;
    for (const LogBody& b : header.bodies) {
      if (b.role != BodyRole::kHand || b.hand != 0) continue;
      const auto pose = poses.find(b.name);
      if (pose == poses.end()) continue;
      AddBodyDraws(b.name, move * pose->second, kGhostColour, draws);
      fingers_drawn = fingers_drawn || b.name.find("finger") != std::string::npos;
    }
    if (!hands_with_logged_fingers.count(0) || !fingers_drawn) {
      AddFallbackHand(step, 0, X_WH_desired, kGhostColour, kGhostColour, draws);
    }
  }

  void AddContacts(const LogStep& step, std::vector<DrawCall>* draws) const {
    const std::string object = ObjectName();
    for (const LogContact& c : step.contacts) {
      // The force on the object pushes along the normal (from b into a) when the object is a.
      const Eigen::Vector3d on_object = c.a == object ? c.normal_W : -c.normal_W;
      if (on_object.norm() < 1e-9) continue;
      const Eigen::Vector3d dir = on_object.normalized();
      const double length =
          std::clamp(c.normal_force_n * kArrowMetresPerNewton, kArrowMin_m, kArrowMax_m);
      const Eigen::Quaterniond z_to_dir =
          Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), dir);
      DrawCall dot;
      dot.mesh = sphere;
      dot.X_WM = Eigen::Translation3f(c.point_W.cast<float>()) * Eigen::Scaling(0.004f);
      dot.colour = kContactColour;
      dot.shading = Shading::kOverlay;
      draws->push_back(dot);
      const double head = std::min(0.01, 0.4 * length);
      const Eigen::Vector3d tail = c.point_W - dir * length;
      DrawCall shaft = dot;
      shaft.mesh = cylinder;
      shaft.X_WM = Eigen::Translation3f((tail + dir * (length - head) / 2).cast<float>()) *
                   z_to_dir.cast<float>() * Eigen::Scaling(0.0018f, 0.0018f, float(length - head));
      draws->push_back(shaft);
      DrawCall tip = dot;
      tip.mesh = cone;
      tip.X_WM = Eigen::Translation3f((c.point_W - dir * head).cast<float>()) *
                 z_to_dir.cast<float>() * Eigen::Scaling(0.006f, 0.006f, float(head));
      draws->push_back(tip);
    }
  }

  const TrialOverlays::Violation* ActiveViolation(double t_s) const {
    for (const auto& v : overlays.violations) {
      if (t_s >= v.t_start_s - 1e-9 && t_s <= v.t_end_s + 1e-9) return &v;
    }
    return nullptr;
  }

  void Frame(double t_s, RgbImage* out) {
    const std::size_t i = StepAt(t_s);
    const LogStep& step = steps[i];
    const std::map<std::string, Pose>& poses = poses_at_step[i];
    std::vector<DrawCall> draws;
    DrawCall floor;
    floor.mesh = cube;
    floor.X_WM = Eigen::Translation3f(camera_target_W.x(), camera_target_W.y(), -0.0005f) *
                 Eigen::Scaling(6.0f, 6.0f, 0.001f);
    floor.colour = Eigen::Vector4f(0.80f, 0.80f, 0.78f, 1.0f);
    floor.shading = Shading::kChecker;
    draws.push_back(floor);
    std::set<int> hands_seen;
    for (const LogBody& b : header.bodies) {
      if (b.role == BodyRole::kGround) continue;  // the checkered floor stands for it
      const auto pose = poses.find(b.name);
      if (pose == poses.end()) continue;
      AddBodyDraws(b.name, pose->second, ColourOf(b), &draws);
      if (b.role == BodyRole::kHand && b.name.find("palm") != std::string::npos) {
        if (!hands_with_logged_fingers.count(b.hand)) {
          const Eigen::Vector4f palm_colour = b.hand > 0 ? kSecondHandColour : kPalmColour;
          AddFallbackHand(step, b.hand, pose->second, palm_colour,
                          b.hand > 0 ? kSecondHandColour : kFingerColour, &draws);
        }
      }
    }
    AddGhost(poses, step, &draws);
    AddContacts(step, &draws);
    gl.Render(ViewAt(poses), draws, out);

    std::string status = std::string(PhaseName(step.phase)) + "  T " + Fixed(step.t_s, 2) + " S";
    if (std::abs(options.speed - 1.0) > 1e-9) status += "  X" + Fixed(options.speed, 2);
    DrawLabel(out, 8, 8, status, kText);
    if (!overlays.title.empty()) DrawLabel(out, 8, 8 + 22, overlays.title, kText, 1);
    if (const auto* v = ActiveViolation(step.t_s)) {
      DrawBorder(out, kViolationRed, 6);
      // Up to two lines along the bottom, broken at a space; the rest is elided.
      const std::size_t fits = std::max<std::size_t>(8, LabelFits(out->width - 24));
      std::vector<std::string> lines;
      std::string rest = v->label;
      while (!rest.empty() && lines.size() < 2) {
        std::size_t cut = rest.size() <= fits ? rest.size() : rest.rfind(' ', fits);
        if (cut == std::string::npos || cut == 0) cut = std::min(fits, rest.size());
        lines.push_back(rest.substr(0, cut));
        rest = rest.substr(std::min(rest.size(), cut + 1));
      }
      if (!rest.empty()) lines.back() = lines.back().substr(0, fits - 3) + "...";
      for (std::size_t k = 0; k < lines.size(); ++k) {
        const int y = out->height - 12 - static_cast<int>(lines.size() - k) * 22;
        DrawLabel(out, 12, y, lines[k], kViolationRed);
      }
    }
  }
};

TrialRenderer::TrialRenderer(const LogHeader& header, std::vector<LogStep> steps,
                             TrialOverlays overlays, RenderOptions options, std::string log_name)
    : impl_(std::make_unique<Impl>(header, std::move(steps), std::move(overlays),
                                   std::move(options), std::move(log_name))) {}

TrialRenderer::~TrialRenderer() = default;

double TrialRenderer::start_s() const { return impl_->steps.front().t_s; }
double TrialRenderer::end_s() const { return impl_->steps.back().t_s; }
const std::string& TrialRenderer::gl_description() const { return impl_->context.description(); }

RgbImage TrialRenderer::FrameAt(double t_s) {
  RgbImage out;
  impl_->Frame(t_s, &out);
  return out;
}

int TrialRenderer::WriteVideo(const std::filesystem::path& file) {
  const RenderOptions& o = impl_->options;
  VideoWriter video(file, o.width, o.height, o.fps);
  const double frame_dt = o.speed / o.fps;
  const long frames = static_cast<long>(std::floor((end_s() - start_s()) / frame_dt + 1e-9)) + 1;
  RgbImage frame;
  for (long k = 0; k < frames; ++k) {
    impl_->Frame(start_s() + static_cast<double>(k) * frame_dt, &frame);
    video.AddFrame(frame);
  }
  video.Finish();
  return video.frames();
}

RgbImage TrialRenderer::ContactSheet() {
  const auto& steps = impl_->steps;
  auto last_of = [&](Phase phase) -> std::optional<double> {
    std::optional<double> t;
    for (const LogStep& s : steps) {
      if (s.phase == phase) t = s.t_s;
    }
    return t;
  };
  std::optional<double> mid_execute;
  {
    std::optional<double> first, last;
    for (const LogStep& s : steps) {
      if (s.phase != Phase::kExecute) continue;
      if (!first) first = s.t_s;
      last = s.t_s;
    }
    if (first) mid_execute = (*first + *last) / 2;
  }
  const std::vector<std::pair<std::string, std::optional<double>>> moments = {
      {"1 END OF SETUP", last_of(Phase::kSetup)},
      {"2 END OF INITIAL HOLD", last_of(Phase::kHoldInitial)},
      {"3 MID-EXECUTION", mid_execute},
      {"4 END OF FINAL HOLD", last_of(Phase::kHoldFinal)},
  };
  const int w = impl_->options.width, h = impl_->options.height;
  RgbImage sheet(2 * w, 2 * h, Rgb{40, 40, 44});
  for (std::size_t k = 0; k < moments.size(); ++k) {
    const int x = static_cast<int>(k % 2) * w, y = static_cast<int>(k / 2) * h;
    RgbImage tile =
        moments[k].second ? FrameAt(*moments[k].second) : RgbImage(w, h, Rgb{70, 70, 76});
    const std::string label =
        moments[k].second ? moments[k].first : moments[k].first + ": NOT IN THE LOG";
    DrawLabel(&tile, std::max(8, w - 8 - LabelWidth(label)), 8, label, kText);
    Blit(tile, x, y, &sheet);
  }
  return sheet;
}

}  // namespace ihm::render
