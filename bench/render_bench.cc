// Render and encode speed of trial videos at 640×480: frames per second of rendering alone (GL
// draw + read back + overlays), of H.264 encoding alone, and of both as `ihmbench render` does.
// The trial: the gelatin box (16,384 textured triangles) turning in a YuMi hand with 8 contacts.
//   build/release/bin/render_bench                       (auto: a GPU's EGL device, else llvmpipe)
//   IHM_GL_PLATFORM=surfaceless build/release/bin/render_bench
#include <cstdlib>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "core/task.h"
#include "fixtures/gripper_model.h"
#include "render/trial_renderer.h"
#include "render/video_writer.h"

namespace {

namespace fs = std::filesystem;
using namespace ihm;

const fs::path kRoot = IHM_SOURCE_ROOT;
constexpr double kTrial_s = 5.0;

render::GlPlatform Platform() {
  const char* name = std::getenv("IHM_GL_PLATFORM");
  return name == nullptr ? render::GlPlatform::kAuto
                         : render::ParseGlPlatform(name, "IHM_GL_PLATFORM");
}

// Five seconds at 100 Hz of the box turning a quarter turn about the grasp axis in a closed hand.
void TurningBox(LogHeader* header, std::vector<LogStep>* steps) {
  const Task task =
      ReadTask(kRoot / "scenes" / "tasks" / "paper" / "level3-009_gelatin_box-task2.json");
  GripperSpec spec;
  spec.preset = "yumi_smart_gripper";
  const fixtures::GripperModel yumi = fixtures::GripperFromSpec(spec, "", "");
  header->task = task.name;
  header->engine = "bench";
  header->dt_s = 0.01;
  LogBody object{"object", BodyRole::kObject, -1, {}, {}};
  ShapePart mesh;
  mesh.kind = ShapePart::Kind::kMesh;
  mesh.mesh_file = task.mesh_path().string();
  mesh.X_BS = task.object.X_MO.inverse();
  object.shape = {mesh};
  header->bodies = {object,
                    {"hand0/palm", BodyRole::kHand, 0, fixtures::PalmShape(yumi), {}},
                    {"hand0/finger_left", BodyRole::kHand, 0, fixtures::FingerShape(yumi), {}},
                    {"hand0/finger_right", BodyRole::kHand, 0, fixtures::FingerShape(yumi), {}}};
  const Pose X_OH = *task.initial.X_OH;
  for (int i = 0; i <= static_cast<int>(kTrial_s * 100); ++i) {
    LogStep s;
    s.t_s = i * 0.01;
    s.phase = Phase::kExecute;
    const Pose X_WH(Eigen::Vector3d(0.5, 0.0, 0.3), Eigen::Quaterniond::Identity());
    const Eigen::Quaterniond turn(
        Eigen::AngleAxisd(M_PI / 2 * s.t_s / kTrial_s, Eigen::Vector3d::UnitZ()));
    s.X_WB["hand0/palm"] = X_WH;
    s.X_WB["object"] = X_WH * Pose(Eigen::Vector3d::Zero(), turn) * X_OH.inverse();
    for (double side : {-1.0, 1.0}) {
      s.X_WB[side < 0 ? "hand0/finger_left" : "hand0/finger_right"] =
          X_WH * Pose::FromTranslation({fixtures::FingerCentreX(yumi), 0, side * 0.02});
      for (int k = 0; k < 4; ++k) {
        LogContact c;
        c.a = "object";
        c.b = side < 0 ? "hand0/finger_left" : "hand0/finger_right";
        c.point_W =
            X_WH * Eigen::Vector3d(0.004 * (k % 2) - 0.002, 0.004 * (k / 2) - 0.002, side * 0.017);
        c.normal_W = X_WH.rotation() * Eigen::Vector3d(0, 0, -side);
        c.normal_force_n = 5.0;
        s.contacts.push_back(c);
      }
    }
    s.grippers.push_back({0, 0.034, 20.0});
    steps->push_back(s);
  }
}

render::TrialRenderer MakeRenderer() {
  LogHeader header;
  std::vector<LogStep> steps;
  TurningBox(&header, &steps);
  render::RenderOptions options;
  options.platform = Platform();
  return render::TrialRenderer(header, steps, {}, options, "bench");
}

void BM_RenderFrames(benchmark::State& state) {
  render::TrialRenderer renderer = MakeRenderer();
  state.SetLabel(renderer.gl_description());
  const int frames = static_cast<int>(kTrial_s * 30);
  for (auto _ : state) {
    for (int k = 0; k < frames; ++k) benchmark::DoNotOptimize(renderer.FrameAt(k / 30.0));
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(frames) * state.iterations(),
                                             benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrames)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EncodeFrames(benchmark::State& state) {
  render::TrialRenderer renderer = MakeRenderer();
  const render::RgbImage frame = renderer.FrameAt(2.5);
  const fs::path file = fs::temp_directory_path() / "ihm_bench_encode.mp4";
  const int frames = static_cast<int>(kTrial_s * 30);
  for (auto _ : state) {
    render::VideoWriter video(file, frame.width, frame.height, 30);
    for (int k = 0; k < frames; ++k) video.AddFrame(frame);
    video.Finish();
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(frames) * state.iterations(),
                                             benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EncodeFrames)->Unit(benchmark::kMillisecond)->UseRealTime();

// What `ihmbench render LOG --out trial.mp4` does per frame: render, overlay, encode.
void BM_RenderAndEncodeVideo(benchmark::State& state) {
  render::TrialRenderer renderer = MakeRenderer();
  state.SetLabel(renderer.gl_description());
  const fs::path file = fs::temp_directory_path() / "ihm_bench_video.mp4";
  int frames = 0;
  for (auto _ : state) frames += renderer.WriteVideo(file);
  state.counters["fps"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderAndEncodeVideo)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
