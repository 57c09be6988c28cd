#pragma once
// Replays an ihmbench.log/1 (never re-simulates it) into frames, MP4 videos and contact sheets:
// the bodies as the log's shapes describe them, contacts with force arrows, the task's contact
// regions on the object, a ghost of the desired hand pose, the phase and time, and a red frame
// while a rule violation is active.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/log.h"
#include "core/pose.h"
#include "core/scene.h"
#include "core/trial_overlays.h"
#include "render/egl_context.h"
#include "render/image.h"

namespace ihm::render {

enum class CameraPreset {
  kFront,   // from in front of the robot (+x), a little above and to the side
  kSide,    // from the robot's right (−y)
  kTop,     // straight down, x up in the image
  kFollow,  // the front view, aimed at the manipulating hand as it moves
  kScene,   // a camera of the scene file (`scene_camera`)
};
// "front", "side", "top", "follow"; nullopt for another name (which may be a scene camera's).
std::optional<CameraPreset> ParseCameraPreset(const std::string& name);

using ihm::TrialOverlays;  // core/trial_overlays.h

using ihm::FallbackHand;  // core/trial_overlays.h

struct RenderOptions {
  int width = 640;
  int height = 480;
  int fps = 30;
  double speed = 1.0;  // 1 real time, 0.25 four times slower
  CameraPreset camera = CameraPreset::kFront;
  CameraSpec scene_camera;  // for kScene
  GlPlatform platform = GlPlatform::kAuto;
  // Overrides the log's object mesh when set (or gives one to a log without), placed at X_OM:
  // the mesh file's frame M in the object frame O.
  std::filesystem::path object_mesh;
  Pose X_OM;
  FallbackHand fallback_hand;
};

class TrialRenderer {
 public:
  // Loads the meshes and textures and makes the GL context. Throws InputError (a missing mesh, a
  // log without steps) naming `log_name`, and RenderError when the machine cannot render.
  TrialRenderer(const LogHeader& header, std::vector<LogStep> steps, TrialOverlays overlays,
                RenderOptions options, std::string log_name);
  ~TrialRenderer();

  double start_s() const;
  double end_s() const;
  const std::string& gl_description() const;

  // The frame at time t (the last logged step at or before it).
  RgbImage FrameAt(double t_s);
  // Frames from start to end at options.fps and options.speed; returns how many were written.
  int WriteVideo(const std::filesystem::path& file);
  // Four key moments side by side, 2 × 2: end of setup, end of the initial hold, mid-execution,
  // end of the final hold (a missing phase leaves its tile blank with a note).
  RgbImage ContactSheet();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ihm::render
