// The rule checker's speed on a long log: 60 s at 100 Hz of a cracker box pinched and carried
// round a circle, its scanned mesh and the hand's boxes declared, judged with and without the
// geometric cross-check (issue target: under 1 s with it, reading the file included).
//   build/release/bin/rules_bench
#include <cmath>
#include <filesystem>

#include <benchmark/benchmark.h>

#include "core/log.h"
#include "core/mesh_io.h"
#include "rules/rule_checker.h"

namespace {

namespace fs = std::filesystem;
using namespace ihm;

const fs::path kRoot = IHM_SOURCE_ROOT;

LogBody Box(const std::string& name, BodyRole role, int hand, const Eigen::Vector3d& size) {
  LogBody body;
  body.name = name;
  body.role = role;
  body.hand = hand;
  ShapePart part;
  part.box_size_m = size;
  body.shape.push_back(part);
  return body;
}

// The log: the pads on the box's two broad faces, the hand carrying it round a 10 cm circle.
fs::path WriteLongLog() {
  const fs::path mesh = kRoot / "data" / "ycb" / "003_cracker_box" / "textured.obj";
  const Eigen::AlignedBox3d bounds = BoundingBox(LoadMesh(mesh));
  LogHeader header;
  header.task = "bench/cracker_box-carry";
  header.engine = "bench";
  header.dt_s = 0.01;
  LogBody object;
  object.name = "object";
  object.role = BodyRole::kObject;
  ShapePart part;
  part.kind = ShapePart::Kind::kMesh;
  part.mesh_file = mesh.string();
  object.shape.push_back(part);
  header.bodies = {object, Box("hand0/palm", BodyRole::kHand, 0, {0.06, 0.06, 0.2}),
                   Box("hand0/finger_left", BodyRole::kHand, 0, {0.054, 0.02, 0.008}),
                   Box("hand0/finger_right", BodyRole::kHand, 0, {0.054, 0.02, 0.008}),
                   Box("table", BodyRole::kFixture, -1, {0.6, 0.6, 0.04})};
  header.bodies.back().X_WB_fixed =
      Pose(Eigen::Vector3d(0.5, 0, 0.18), Eigen::Quaterniond::Identity());
  const fs::path file = fs::temp_directory_path() / "ihm_rules_bench.jsonl";
  LogWriter writer(file, header);
  const Eigen::Vector3d centre = bounds.center();
  const double half_y = bounds.sizes().y() / 2;
  for (int i = 0; i < 6000; ++i) {
    LogStep step;
    step.t_s = i * 0.01;
    step.phase = i < 500 ? Phase::kHoldInitial : i < 5500 ? Phase::kExecute : Phase::kHoldFinal;
    const double a = i < 500 || i >= 5500 ? 0.0 : 2 * M_PI * (i - 500) / 5000.0;
    const Eigen::Vector3d at(0.5 + 0.1 * std::sin(a), 0.1 * (1 - std::cos(a)), 0.4);
    const Pose X_WO(at - centre, Eigen::Quaterniond::Identity());
    step.X_WB["object"] = X_WO;
    // The pads' thin axis (z) along y, each 4 mm off its face: touching it.
    const Eigen::Quaterniond pad_turn(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
    for (int side : {-1, 1}) {
      const Eigen::Vector3d pad = at + Eigen::Vector3d(0, side * (half_y + 0.004), 0);
      step.X_WB[side < 0 ? "hand0/finger_left" : "hand0/finger_right"] = Pose(pad, pad_turn);
      step.contacts.push_back({"object", side < 0 ? "hand0/finger_left" : "hand0/finger_right",
                               at + Eigen::Vector3d(0, side * half_y, 0),
                               Eigen::Vector3d(0, side, 0), 10.0});
    }
    step.X_WB["hand0/palm"] = Pose(at + Eigen::Vector3d(0, 0, bounds.sizes().z() / 2 + 0.11),
                                   Eigen::Quaterniond::Identity());
    step.grippers.push_back({0, 2 * half_y, 20.0});
    writer.Write(step);
  }
  writer.Close();
  return file;
}

void BM_CheckLongLog(benchmark::State& state) {
  static const fs::path file = WriteLongLog();
  const bool geometry = state.range(0) == 1;
  for (auto _ : state) {
    LogReader reader(file);
    std::vector<LogStep> steps;
    LogStep step;
    while (reader.Next(&step)) steps.push_back(step);
    std::string why;
    const auto solids = geometry ? rules::LoadLogGeometry(reader.header(), file, &why) : nullptr;
    const rules::Verdict v = rules::CheckSteps(reader.header(), steps, {}, solids.get());
    if (v.outcome() != "success") state.SkipWithError(("verdict " + v.outcome()).c_str());
    benchmark::DoNotOptimize(v);
  }
  state.SetLabel(geometry ? "60 s at 100 Hz, geometric cross-check"
                          : "60 s at 100 Hz, logged contacts only");
}
BENCHMARK(BM_CheckLongLog)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
