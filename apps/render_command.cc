// ihmbench render: a log replayed into an MP4 or PNG stills. What the log cannot say (the task's
// contact regions and desired pose, the rule violations) is found here and handed to render/.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "apps/commands.h"
#include "apps/paths.h"
#include "apps/task_index.h"
#include "core/input_error.h"
#include "core/log.h"
#include "core/scene.h"
#include "core/task.h"
#include "core/task_assets.h"
#include "fixtures/gripper_model.h"
#include "render/image.h"
#include "render/render_error.h"
#include "render/trial_renderer.h"
#include "rules/rule_checker.h"
#include "scoring/contact_error.h"
#include "scoring/object_model.h"

namespace ihm::apps {
namespace {

namespace fs = std::filesystem;

bool IsFile(const fs::path& path) {
  std::error_code ec;
  return !path.empty() && fs::is_regular_file(path, ec);
}

std::string ExtraPath(const LogHeader& header, const char* key) {
  const auto it = header.extra.find(key);
  return it != header.extra.end() && it->is_string() ? it->get<std::string>() : std::string();
}

// The task named by --task, else the log's task_file, else a shipped task of the log's name.
std::optional<Task> FindLogTask(const LogHeader& header, const std::string& task_option) {
  if (!task_option.empty()) {
    Task task = IsFile(task_option)
                    ? ReadTask(task_option)
                    : FindTask(LoadTaskIndex({(DataRoot() / "scenes" / "tasks").string()}),
                               task_option, "--task");
    // Another task's object and goal drawn over this log's motion would be a picture of nothing.
    if (task.name != header.task) {
      throw InputError("--task", "",
                       "\"" + task.name + "\" is not the log's task (\"" + header.task + "\")");
    }
    return task;
  }
  const std::string task_file = ExtraPath(header, "task_file");
  if (IsFile(task_file)) return ReadTask(task_file);
  const auto tasks = LoadTaskIndex({(DataRoot() / "scenes" / "tasks").string()});
  const auto it = tasks.find(header.task);
  if (it != tasks.end()) return it->second;
  return std::nullopt;
}

// Triangles whose three corners are region vertices: the region as the object's mesh holds it.
std::vector<int> RegionFaces(scoring::ObjectModel& object, const Task& task, const GraspSpec& grasp,
                             MeshCache& meshes) {
  if (!grasp.contact_region) return {};
  const std::vector<int> vertices = scoring::RegionVertices(object, task, grasp, meshes);
  const std::set<int> in_region(vertices.begin(), vertices.end());
  std::vector<int> faces;
  const TriangleMesh& mesh = object.mesh();
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    if (in_region.count(t[0]) && in_region.count(t[1]) && in_region.count(t[2]))
      faces.push_back(static_cast<int>(f));
  }
  return faces;
}

std::string LoggedObjectMesh(const LogHeader& header) {
  for (const LogBody& b : header.bodies) {
    if (b.role == BodyRole::kObject && !b.shape.empty() &&
        b.shape[0].kind == ShapePart::Kind::kMesh) {
      return b.shape[0].mesh_file;
    }
  }
  return {};
}

std::pair<int, int> ParseSize(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X') ||
      w < 16 || h < 16 || w > 8192 || h > 8192) {
    throw InputError("--size", "",
                     "expected WIDTHxHEIGHT with 16 to 8192 pixels a side, got \"" + text + "\"");
  }
  return {w, h};
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// An hour at 30 fps: a longer video of one trial is a mistyped --speed (and gigabytes of disk).
constexpr double kMaxVideoFrames = 108000;

}  // namespace

int RenderLog(const RenderCommandOptions& options) {
  const fs::path out = options.out_file;
  const std::string extension = Lower(out.extension().string());
  if (extension != ".mp4" && extension != ".png") {
    throw InputError(
        "--out", "",
        "expected a .mp4 (video) or .png (stills) file, got \"" + options.out_file + "\"");
  }
  if (options.at_s && extension != ".png")
    throw InputError("--at", "", "a single frame is written to a .png --out");
  if (!options.sheet_file.empty() &&
      Lower(fs::path(options.sheet_file).extension().string()) != ".png") {
    throw InputError("--sheet", "", "expected a .png file, got \"" + options.sheet_file + "\"");
  }
  if (options.fps < 1 || options.fps > 240)
    throw InputError("--fps", "", "expected 1 to 240, got " + std::to_string(options.fps));
  if (!(options.speed > 0.0 && options.speed <= 100.0)) {
    throw InputError("--speed", "",
                     "expected a factor in (0, 100], got " + std::to_string(options.speed));
  }

  CheckOutputFile(out, "--out");
  if (!options.sheet_file.empty()) CheckOutputFile(options.sheet_file, "--sheet");
  if (options.at_s && !std::isfinite(*options.at_s))
    throw InputError("--at", "",
                     "expected a time in seconds, got " + std::to_string(*options.at_s));
  LogReader reader(options.log_file);
  const LogHeader header = reader.header();
  std::vector<LogStep> steps;
  for (LogStep step; reader.Next(&step);) steps.push_back(step);
  if (reader.truncated_last_line()) {
    std::fprintf(stderr, "%s:%d: the last line is cut short; rendering the %zu steps before it\n",
                 options.log_file.c_str(), *reader.truncated_last_line(), steps.size());
  }

  if (extension == ".mp4" && !steps.empty()) {
    const double frames = (steps.back().t_s - steps.front().t_s) / options.speed * options.fps;
    if (frames > kMaxVideoFrames) {
      throw InputError("--speed", "",
                       "the video would have " + std::to_string(static_cast<long long>(frames)) +
                           " frames, more than " + std::to_string(kMaxVideoFrames) +
                           " (a faster --speed or a lower --fps)");
    }
  }

  render::RenderOptions render;
  render::TrialOverlays overlays;
  const auto [width, height] = ParseSize(options.size);
  if (extension == ".mp4" && (width % 2 != 0 || height % 2 != 0)) {
    throw InputError("--size", "",
                     "an H.264 video needs an even width and height, got \"" + options.size + "\"");
  }
  render.width = width;
  render.height = height;
  render.fps = options.fps;
  render.speed = options.speed;
  render.platform = render::ParseGlPlatform(options.gl_platform, "--gl-platform");

  if (const auto preset = render::ParseCameraPreset(options.camera)) {
    render.camera = *preset;
  } else {
    const std::string scene_file =
        !options.scene_file.empty() ? options.scene_file : ExtraPath(header, "scene_file");
    std::vector<std::string> names = {"front", "side", "top", "follow"};
    if (IsFile(scene_file)) {
      const Scene scene = ReadScene(scene_file);
      for (const CameraSpec& c : scene.cameras) {
        if (c.name == options.camera) {
          render.camera = render::CameraPreset::kScene;
          render.scene_camera = c;
        }
        // A scene's camera named like a preset is reached as the preset: listed once.
        if (std::find(names.begin(), names.end(), c.name) == names.end()) names.push_back(c.name);
      }
    }
    if (render.camera != render::CameraPreset::kScene) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw InputError("--camera", "",
                       "unknown camera \"" + options.camera + "\" (expected one of: " + list + ")");
    }
  }

  GripperSpec fallback;
  fallback.preset = "yumi_smart_gripper";
  const fixtures::GripperModel yumi = fixtures::GripperFromSpec(fallback, "", "");
  render.fallback_hand.palm_H = fixtures::PalmShape(yumi);
  render.fallback_hand.finger_box_m = fixtures::FingerBoxSize(yumi);
  render.fallback_hand.finger_centre_x_m = fixtures::FingerCentreX(yumi);

  if (const std::optional<Task> task = FindLogTask(header, options.task)) {
    overlays.title = task->name;
    overlays.X_OH_desired = task->desired.X_OH;
    // The task's mesh is the one its region face indices refer to; it wins when named.
    if (!options.task.empty() || !IsFile(LoggedObjectMesh(header))) {
      render.object_mesh = task->mesh_path();
      render.X_OM = task->object.X_MO.inverse();
    }
    MeshCache meshes;
    scoring::ObjectModel object(*meshes.Get(task->mesh_path()), task->object.X_MO);
    overlays.initial_region_faces = RegionFaces(object, *task, task->initial, meshes);
    overlays.desired_region_faces = RegionFaces(object, *task, task->desired, meshes);
  } else {
    overlays.title = header.task;
    std::fprintf(stderr,
                 "%s: no task \"%s\" found (name it with --task); contact regions and the desired "
                 "pose are not drawn\n",
                 options.log_file.c_str(), header.task.c_str());
  }
  // The violations `ihmbench check` finds, the geometric cross-check included.
  std::string no_geometry;
  const auto geometry = rules::LoadLogGeometry(header, options.log_file, &no_geometry);
  for (const auto& v : rules::CheckSteps(header, steps, {}, geometry.get()).violations) {
    overlays.violations.push_back({v.t_start_s, v.t_end_s, v.rule + ": " + v.sentence});
  }

  const auto started = std::chrono::steady_clock::now();
  render::TrialRenderer renderer(header, std::move(steps), std::move(overlays), render,
                                 options.log_file);
  std::string what;
  if (extension == ".mp4") {
    const int frames = renderer.WriteVideo(out);
    what = std::to_string(frames) + " frames at " + std::to_string(options.fps) + " fps";
  } else if (options.at_s) {
    render::WritePng(renderer.FrameAt(*options.at_s), out);
    char at[32];
    std::snprintf(at, sizeof at, "%.3f", *options.at_s);
    what = std::string("the frame at ") + at + " s";
  } else {
    render::WritePng(renderer.ContactSheet(), out);
    what = "a contact sheet of 4 key moments";
  }
  if (!options.sheet_file.empty()) render::WritePng(renderer.ContactSheet(), options.sheet_file);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::printf("wrote %s: %s, %dx%d, in %.1f s [%s]\n", options.out_file.c_str(), what.c_str(),
              width, height, seconds, renderer.gl_description().c_str());
  if (!options.sheet_file.empty())
    std::printf("wrote %s: a contact sheet of 4 key moments\n", options.sheet_file.c_str());
  return 0;
}

int RunRender(const RenderCommandOptions& options) {
  try {
    return RenderLog(options);
  } catch (const render::RenderError& e) {
    std::fprintf(stderr, "ihmbench render: cannot render on this machine: %s\n", e.what());
    return 1;
  }
}

}  // namespace ihm::apps
