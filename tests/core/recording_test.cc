// The recording importer: each body's samples on its own clock, interpolated to the log's rate,
// gaps left out, steps only where every body has samples.
#include "core/recording.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "core/log.h"

namespace ihm {
namespace {

namespace fs = std::filesystem;

struct Files {
  fs::path dir, recording, log;
};

// A recording of `poses_csv` with the object and a pad, the holds at 0, 0.1 and 0.2 s.
Files Write(const std::string& poses_csv, const std::string& name) {
  Files f;
  f.dir = fs::temp_directory_path() / ("ihm_recording_" + name);
  fs::remove_all(f.dir);
  fs::create_directories(f.dir);
  f.recording = f.dir / "recording.json";
  f.log = f.dir / "log.jsonl";
  std::ofstream(f.dir / "poses.csv") << "t_s,body,x_m,y_m,z_m,qw,qx,qy,qz\n" << poses_csv;
  std::ofstream(f.recording) << R"({"format": "ihmbench.recording/1", "task": "t",
    "poses": "poses.csv", "rate_hz": 100, "max_gap_s": 0.05,
    "phases": {"hold_initial": 0.0, "execute": 0.1, "hold_final": 0.2, "end": 0.3},
    "bodies": [{"name": "object", "role": "object", "shape": [{"box_m": [0.03, 0.03, 0.03]}]},
               {"name": "hand0/finger_left", "role": "hand", "hand": 0}]})";
  return f;
}

std::vector<LogStep> Steps(const fs::path& log) {
  LogReader reader(log);
  std::vector<LogStep> steps;
  LogStep step;
  while (reader.Next(&step)) steps.push_back(step);
  return steps;
}

TEST(Recording, InterpolatesEachBodyOnItsOwnClock) {
  // The object at 100 Hz moving 1 cm/s along x, turning about z; the pad at 25 Hz, offset.
  std::string csv;
  char row[200];
  for (int i = 0; i <= 30; ++i) {
    const double t = i * 0.01, a = 0.5 * t;
    std::snprintf(row, sizeof row, "%.4f,object,%.6f,0,0.3,%.9f,0,0,%.9f\n", t, 0.5 + 0.01 * t,
                  std::cos(a / 2), std::sin(a / 2));
    csv += row;
  }
  for (int i = 0; i <= 8; ++i) {
    const double t = -0.005 + i * 0.04;
    std::snprintf(row, sizeof row, "%.4f,hand0/finger_left,%.6f,0.02,0.3,1,0,0,0\n", t, t);
    csv += row;
  }
  const Files f = Write(csv, "clock");
  const RecordingImport import = ImportRecording(f.recording, f.log);
  const std::vector<LogStep> steps = Steps(f.log);
  ASSERT_EQ(import.steps, 30);
  ASSERT_EQ(steps.size(), 30u);
  EXPECT_EQ(steps[5].phase, Phase::kHoldInitial);
  EXPECT_EQ(steps[15].phase, Phase::kExecute);
  EXPECT_EQ(steps[25].phase, Phase::kHoldFinal);
  for (const LogStep& s : steps) {
    EXPECT_NEAR(s.X_WB.at("object").translation().x(), 0.5 + 0.01 * s.t_s, 1e-9);
    EXPECT_NEAR(Eigen::AngleAxisd(s.X_WB.at("object").rotation()).angle(), 0.5 * s.t_s, 1e-7);
    EXPECT_NEAR(s.X_WB.at("hand0/finger_left").translation().x(), s.t_s, 1e-9);  // between samples
  }
  LogReader reader(f.log);
  EXPECT_EQ(reader.header().bodies[0].shape.size(), 1u);
  EXPECT_TRUE(reader.header().extra.contains("recording"));
}

TEST(Recording, LeavesAGapOutAndStepsOnlyWhereEveryBodyHasSamples) {
  std::string csv;
  char row[200];
  for (int i = 0; i <= 30; ++i) {
    std::snprintf(row, sizeof row, "%.4f,object,0.5,0,0.3,1,0,0,0\n", i * 0.01);
    csv += row;
  }
  // The pad from 0.05 s on, lost (occluded) between 0.12 and 0.2 s.
  for (double t : {0.05, 0.08, 0.12, 0.2, 0.25, 0.3}) {
    std::snprintf(row, sizeof row, "%.4f,hand0/finger_left,0,0.02,0.3,1,0,0,0\n", t);
    csv += row;
  }
  const Files f = Write(csv, "gap");
  ImportRecording(f.recording, f.log);
  const std::vector<LogStep> steps = Steps(f.log);
  ASSERT_FALSE(steps.empty());
  EXPECT_NEAR(steps.front().t_s, 0.05, 1e-9);  // the pad's first sample
  for (const LogStep& s : steps) {
    const bool in_gap = s.t_s > 0.12 + 1e-9 && s.t_s < 0.2 - 1e-9;
    EXPECT_EQ(s.X_WB.count("hand0/finger_left"), in_gap ? 0u : 1u) << s.t_s;
  }
}

TEST(Recording, ABadRowNamesItsLineAndLeavesNoLog) {
  const Files f = Write("0,object,0.5,0,0.3,1,0,0,0\n0.1,object,0.5,0,oops,1,0,0,0\n", "bad");
  try {
    ImportRecording(f.recording, f.log);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("poses.csv:3"), std::string::npos) << e.what();
    EXPECT_EQ(e.field(), "z_m");
  }
  EXPECT_FALSE(fs::exists(f.log));
}

}  // namespace
}  // namespace ihm
