// The renderer on logs built here: pixels where the object, its contact regions and the sky must
// be, the violation frame, the contact sheet, an MP4 decoded back, and EGL failing gracefully.
#include "render/trial_renderer.h"

#include <cmath>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "core/mesh.h"
#include "core/mesh_io.h"
#include "render/egl_context.h"
#include "render/image.h"
#include "render/render_error.h"
#include "render/video_writer.h"
#include "tests/support/expect_input_error.h"

namespace ihm::render {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 320, kHeight = 240;
constexpr double kFovDeg = 40.0;
const Eigen::Vector3d kObject_W(0.5, 0.0, 0.3);
const Eigen::Vector3d kEye_W(0.5, -0.35, 0.3);  // level with the object, looking along +y

// Two 5 cm cubes side by side along x, centred at x = ∓3 cm; *front_faces gets, per cube, the
// two triangles facing −y (towards the camera).
TriangleMesh TwoCubes(std::vector<std::vector<int>>* front_faces) {
  TriangleMesh mesh;
  for (double cx : {-0.03, 0.03}) {
    const int base = static_cast<int>(mesh.vertices.size());
    for (int i = 0; i < 8; ++i) {
      mesh.vertices.emplace_back(cx + ((i & 1) ? 0.025 : -0.025), (i & 2) ? 0.025 : -0.025,
                                 (i & 4) ? 0.025 : -0.025);
    }
    // Quads (outward, counter-clockwise), two triangles each.
    const int quads[6][4] = {{0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2},
                             {1, 3, 7, 5}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    front_faces->push_back({});
    for (const auto& q : quads) {
      const int first = static_cast<int>(mesh.faces.size());
      mesh.faces.push_back({base + q[0], base + q[1], base + q[2]});
      mesh.faces.push_back({base + q[0], base + q[2], base + q[3]});
      if (FaceNormal(mesh, first).y() < -0.9)
        front_faces->back().insert(front_faces->back().end(), {first, first + 1});
    }
  }
  return mesh;
}

// Where a point of the world lands in the image of the level camera above.
Eigen::Vector2d Project(const Eigen::Vector3d& p_W) {
  const double f = (kHeight / 2.0) / std::tan(kFovDeg / 2 * M_PI / 180);
  const double depth = p_W.y() - kEye_W.y();
  return {kWidth / 2.0 + f * (p_W.x() - kEye_W.x()) / depth,
          kHeight / 2.0 - f * (p_W.z() - kEye_W.z()) / depth};
}

// The pixel at p; a point outside the image fails the test (and reads a magenta sentinel).
Rgb PixelAt(const RgbImage& image, const Eigen::Vector2d& p) {
  const int x = static_cast<int>(p.x()), y = static_cast<int>(p.y());
  const bool inside = x >= 0 && y >= 0 && x < image.width && y < image.height;
  EXPECT_TRUE(inside) << "pixel (" << x << ", " << y << ") is outside the image";
  return inside ? image.At(x, y) : Rgb{255, 0, 255};
}

struct Fixture {
  LogHeader header;
  std::vector<LogStep> steps;
  TrialOverlays overlays;
  RenderOptions options;
};

// A log of `seconds` of the two cubes standing still, a step every 10 ms, first half setup.
Fixture CubesLog(double seconds = 1.0) {
  Fixture f;
  std::vector<std::vector<int>> front;
  const fs::path mesh_file = fs::temp_directory_path() / "ihm_render_two_cubes.stl";
  WriteStl(TwoCubes(&front), mesh_file);
  f.header.task = "test/two_cubes";
  f.header.engine = "test";
  f.header.dt_s = 0.01;
  LogBody object;
  object.name = "object";
  ShapePart mesh;
  mesh.kind = ShapePart::Kind::kMesh;
  mesh.mesh_file = mesh_file.string();
  object.shape = {mesh};
  f.header.bodies = {object};
  const int n = static_cast<int>(std::lround(seconds / 0.01));
  for (int i = 0; i <= n; ++i) {
    LogStep s;
    s.t_s = i * 0.01;
    s.phase = i < n / 2 ? Phase::kSetup : Phase::kHoldInitial;
    s.X_WB["object"] = Pose::FromTranslation(kObject_W);
    f.steps.push_back(s);
  }
  f.overlays.initial_region_faces = front[0];
  f.overlays.desired_region_faces = front[1];
  f.options.width = kWidth;
  f.options.height = kHeight;
  f.options.camera = CameraPreset::kScene;
  f.options.scene_camera.position_W = kEye_W;
  f.options.scene_camera.target_W = kObject_W;
  f.options.scene_camera.fov_y_deg = kFovDeg;
  f.options.platform = GlPlatform::kSurfaceless;
  return f;
}

TrialRenderer Make(const Fixture& f) {
  return TrialRenderer(f.header, f.steps, f.overlays, f.options, "cubes.jsonl");
}

TEST(TrialRenderer, PixelsShowTheSkyTheObjectAndItsRedAndBlueRegions) {
  const Fixture f = CubesLog();
  TrialRenderer renderer = Make(f);
  const RgbImage frame = renderer.FrameAt(0.5);
  ASSERT_EQ(frame.width, kWidth);
  ASSERT_EQ(frame.height, kHeight);

  // Sky: the clear colour, far from the object and the labels.
  const Rgb sky = frame.At(kWidth - 10, 60);
  EXPECT_NEAR(sky.r, 219, 3);
  EXPECT_NEAR(sky.g, 227, 3);
  EXPECT_NEAR(sky.b, 237, 3);
  // Just above the cubes is sky too: the object is where its pose puts it, not larger.
  const Eigen::Vector2d above = Project(kObject_W + Eigen::Vector3d(-0.03, -0.025, 0.035));
  const Rgb over = PixelAt(frame, above);
  EXPECT_NEAR(over.b, 237, 3);

  // The left cube's front face is the initial region (red), the right one's the desired (blue).
  const Eigen::Vector2d left = Project(kObject_W + Eigen::Vector3d(-0.03, -0.025, 0.0));
  const Eigen::Vector2d right = Project(kObject_W + Eigen::Vector3d(0.03, -0.025, 0.0));
  const Rgb red = PixelAt(frame, left);
  const Rgb blue = PixelAt(frame, right);
  EXPECT_GT(red.r, red.g + 50) << int(red.r) << "," << int(red.g) << "," << int(red.b);
  EXPECT_GT(red.r, red.b + 50);
  EXPECT_GT(blue.b, blue.r + 50) << int(blue.r) << "," << int(blue.g) << "," << int(blue.b);
  EXPECT_GT(blue.b, blue.g + 30);

  // Without regions the same pixels are the object's plain colour: neither red nor blue.
  Fixture plain = CubesLog();
  plain.overlays = {};
  TrialRenderer plain_renderer = Make(plain);
  const RgbImage plain_frame = plain_renderer.FrameAt(0.5);
  const Rgb object = PixelAt(plain_frame, left);
  EXPECT_LT(std::abs(int(object.r) - int(object.b)), 50);
  EXPECT_GT(std::abs(int(object.r) - int(sky.r)) + std::abs(int(object.b) - int(sky.b)), 40);
}

TEST(TrialRenderer, AnActiveViolationFramesTheImageInRed) {
  Fixture f = CubesLog();
  f.overlays.violations.push_back({0.2, 0.4, "R-hold: the object slid"});
  TrialRenderer renderer = Make(f);
  const Rgb during = renderer.FrameAt(0.3).At(1, 1);
  EXPECT_EQ(during.r, 220);
  EXPECT_EQ(during.g, 30);
  const Rgb after = renderer.FrameAt(0.8).At(1, 1);
  EXPECT_NEAR(after.r, 219, 3);
  EXPECT_NEAR(after.b, 237, 3);
}

// Pixels tinted like a region (red or blue), away from the image's border and its labels.
int RegionPixels(const RgbImage& image) {
  int n = 0;
  for (int y = 24; y < image.height - 4; ++y) {
    for (int x = 4; x < image.width - 4; ++x) {
      const Rgb p = image.At(x, y);
      n += (p.r > p.g + 50 && p.r > p.b + 50) || (p.b > p.r + 50 && p.b > p.g + 30);
    }
  }
  return n;
}

// A toss: the object rises 0.6 m and falls back. Every preset keeps it in view throughout, where a
// camera aimed at where it began would lose it at the top.
TEST(TrialRenderer, ThePresetCamerasKeepAThrownObjectInView) {
  Fixture f = CubesLog(1.0);
  for (LogStep& s : f.steps) {
    const double t = s.t_s;
    s.X_WB["object"] = Pose::FromTranslation(kObject_W + Eigen::Vector3d(0, 0, 2.4 * t * (1 - t)));
  }
  for (const CameraPreset camera : {CameraPreset::kFront, CameraPreset::kSide}) {
    f.options.camera = camera;
    TrialRenderer renderer = Make(f);
    for (const double t : {0.0, 0.5, 1.0}) {
      EXPECT_GT(RegionPixels(renderer.FrameAt(t)), 20) << "camera " << int(camera) << " at " << t;
    }
  }
}

TEST(TrialRenderer, TheContactSheetHoldsFourTilesAndSaysWhichPhasesAreMissing) {
  const Fixture f = CubesLog();
  TrialRenderer renderer = Make(f);
  const RgbImage sheet = renderer.ContactSheet();
  EXPECT_EQ(sheet.width, 2 * kWidth);
  EXPECT_EQ(sheet.height, 2 * kHeight);
  // Tiles 1 and 2 are frames (sky at their right edge); 3 and 4 (no execute, no final hold) blank.
  EXPECT_NEAR(sheet.At(kWidth - 10, 60).b, 237, 3);
  EXPECT_NEAR(sheet.At(2 * kWidth - 10, 60).b, 237, 3);
  const Rgb blank = sheet.At(kWidth / 2, kHeight + kHeight / 2);
  EXPECT_EQ(blank.r, 70);
  EXPECT_EQ(blank.b, 76);
  const fs::path png = fs::temp_directory_path() / "ihm_render_sheet.png";
  WritePng(sheet, png);
  const RgbImage back = ReadPng(png);
  EXPECT_EQ(back.width, sheet.width);
  EXPECT_EQ(back.rgb, sheet.rgb);
}

TEST(TrialRenderer, AVideoDecodesBackWithEveryFrameAtItsSize) {
  Fixture f = CubesLog(1.0);
  f.options.fps = 30;
  const fs::path mp4 = fs::temp_directory_path() / "ihm_render_test.mp4";
  {
    TrialRenderer renderer = Make(f);
    EXPECT_EQ(renderer.WriteVideo(mp4), 31);  // 0 to 1 s at 30 fps, both ends
  }
  const VideoInfo info = ProbeVideo(mp4);
  EXPECT_EQ(info.frames, 31);
  EXPECT_EQ(info.width, kWidth);
  EXPECT_EQ(info.height, kHeight);
  EXPECT_NEAR(info.fps, 30.0, 1e-6);
  EXPECT_EQ(info.codec, "h264");

  // Half speed: twice the frames for the same second of trial.
  f.options.speed = 0.5;
  TrialRenderer slow = Make(f);
  EXPECT_EQ(slow.WriteVideo(mp4), 61);
  EXPECT_EQ(ProbeVideo(mp4).frames, 61);
}

TEST(TrialRenderer, RenderersOnTwoThreadsDrawTheSameFrame) {
  const Fixture f = CubesLog();
  std::vector<RgbImage> frames(2);
  std::vector<std::thread> threads;
  for (int k = 0; k < 2; ++k) {
    threads.emplace_back([&, k] {
      TrialRenderer renderer = Make(f);
      for (int i = 0; i < 5; ++i) frames[k] = renderer.FrameAt(0.1 * i);
    });
  }
  for (auto& t : threads) t.join();
  ASSERT_EQ(frames[0].width, kWidth);
  EXPECT_EQ(frames[0].rgb, frames[1].rgb);
  // And one made afterwards, on this thread, still works.
  EXPECT_EQ(Make(f).FrameAt(0.4).rgb, frames[0].rgb);
}

TEST(TrialRenderer, AMissingMeshNamesTheLogAndField) {
  Fixture f = CubesLog();
  f.header.bodies[0].shape[0].mesh_file = "/nonexistent/object.obj";
  const std::string message = testing::InputErrorOf([&] { Make(f); });
  EXPECT_NE(message.find("cubes.jsonl: field 'bodies[0].shape[0].mesh'"), std::string::npos)
      << message;
  EXPECT_NE(message.find("--task"), std::string::npos) << message;
}

TEST(TrialRenderer, AHandWithOnlyItsPalmLoggedIsDrawnFromTheFallbackAndItsWidth) {
  Fixture f = CubesLog();
  LogBody palm;
  palm.name = "hand0/palm";
  palm.role = BodyRole::kHand;
  palm.hand = 0;
  f.header.bodies.push_back(palm);
  f.options.fallback_hand.palm_H = {};
  ShapePart palm_box;
  palm_box.box_size_m = {0.04, 0.05, 0.08};
  palm_box.X_BS = Pose::FromTranslation({-0.055, 0, 0});
  f.options.fallback_hand.palm_H = {palm_box};
  // The hand left of the cubes, approaching along +x: its palm shows beside them.
  const Pose X_WH = Pose::FromTranslation(kObject_W + Eigen::Vector3d(-0.07, 0, 0));
  for (LogStep& s : f.steps) {
    s.X_WB["hand0/palm"] = X_WH;
    s.grippers.push_back({0, 0.03, 10.0});
  }
  TrialRenderer renderer = Make(f);
  const RgbImage frame = renderer.FrameAt(0.5);
  const Eigen::Vector2d palm_px =
      Project(X_WH * Eigen::Vector3d(-0.055, 0, 0) + Eigen::Vector3d(0, -0.025, 0));
  const Rgb dark = PixelAt(frame, palm_px);
  EXPECT_LT(dark.r, 120) << "the palm should be drawn, dark grey";
  // A finger: pads 3 cm apart (the logged width), each 6 mm thick, centred 1.25 cm behind H.
  const Eigen::Vector2d finger_px =
      Project(X_WH * Eigen::Vector3d(-0.0125, 0, 0.018) + Eigen::Vector3d(0, -0.006, 0));
  const Rgb finger = PixelAt(frame, finger_px);
  EXPECT_LT(finger.b, 200) << "a finger should be drawn where the width puts it";
  const Eigen::Vector2d gap_px =
      Project(X_WH * Eigen::Vector3d(-0.0125, 0, 0.0) + Eigen::Vector3d(0, -0.006, 0));
  EXPECT_NEAR(PixelAt(frame, gap_px).b, 237, 3) << "between the fingers is sky";
}

TEST(EglContext, ForcingTheDevicePlatformWithoutAGpuFailsWithWhatToInstall) {
  try {
    EglContext context(GlPlatform::kDevice);
    GTEST_SKIP() << "this machine has a hardware EGL device: " << context.description();
  } catch (const RenderError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("EGL device platform"), std::string::npos) << message;
    EXPECT_NE(message.find("install"), std::string::npos) << message;
  }
}

TEST(EglContext, SurfacelessMesaGivesACoreContext) {
  const EglContext context(GlPlatform::kSurfaceless);
  EXPECT_NE(context.description().find("surfaceless"), std::string::npos) << context.description();
}

TEST(Image, LabelsAndBordersDrawWhereAsked) {
  RgbImage image(100, 40, Rgb{255, 255, 255});
  DrawLabel(&image, 2, 2, "R-HOLD 1.5 S", Rgb{255, 0, 0});
  int red = 0;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 100; ++x) red += image.At(x, y).r == 255 && image.At(x, y).g == 0;
  }
  EXPECT_GT(red, 50);
  EXPECT_EQ(image.At(99, 39).g, 255);  // outside the label
  DrawBorder(&image, Rgb{0, 0, 255}, 3);
  EXPECT_EQ(image.At(0, 20).b, 255);
  EXPECT_EQ(image.At(0, 20).r, 0);
  EXPECT_EQ(image.At(99, 39).r, 0);
  EXPECT_GT(LabelWidth("AB"), LabelWidth("A"));
}

}  // namespace
}  // namespace ihm::render
