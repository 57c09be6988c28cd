// ihmbench render: a log replayed into an MP4 or PNG stills. What the log cannot say (the task's
// contact regions and desired pose, the rule violations) is found here and handed to render/.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "apps/commands.h"
#include "apps/log_overlays.h"
#include "apps/paths.h"
#include "core/input_error.h"
#include "core/log.h"
#include "core/scene.h"
#include "render/image.h"
#include "render/render_error.h"
#include "render/trial_renderer.h"

namespace ihm::apps {
namespace {

namespace fs = std::filesystem;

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
  auto [header, steps] = ReadWholeLog(options.log_file, "rendering");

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
        !options.scene_file.empty() ? options.scene_file : LogExtraPath(header, "scene_file");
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

  render.fallback_hand = YumiFallbackHand();

  LogOverlays found = OverlaysForLog(header, steps, options.log_file, options.task);
  render::TrialOverlays overlays = std::move(found.overlays);
  render.object_mesh = found.object_mesh;
  render.X_OM = found.X_OM;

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
