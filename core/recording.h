#pragma once
// A real robot's recording made into a log: timestamped poses of the object and the hand's links
// at any rate (motion capture, a tracker, forward kinematics), each body on its own clock, plus
// their shapes and the times of the protocol's phases → ihmbench.log/1 at a fixed rate, which
// `ihmbench check` then judges from the geometry (docs/rules.md, "Recordings").
#include <filesystem>
#include <string>
#include <vector>

namespace ihm {

inline constexpr const char* kRecordingFormat = "ihmbench.recording/1";

// What an import made of each body.
struct RecordedBody {
  std::string name;
  int samples = 0;      // rows of the poses file
  int steps_posed = 0;  // log steps with its pose (the rest fall in gaps or outside it)
  double longest_gap_s = 0.0;
};

struct RecordingImport {
  int steps = 0;
  double rate_hz = 0.0;
  std::vector<RecordedBody> bodies;  // those with samples
};

// Reads `recording` (an ihmbench.recording/1 file naming its poses CSV) and writes the log to
// `log`, from the first phase's start to `end` at rate_hz, within the times every tracked body
// has samples (past either end a missing pad would read as a release). A body's pose at a step
// is interpolated (linearly, and by slerp) between its two samples
// around it; a step farther than max_gap_s from either, or outside the body's samples, leaves it
// out. Throws InputError naming the file, line and field of the first bad value; `log` is written
// through a temporary file, so a failed import leaves no partial log.
RecordingImport ImportRecording(const std::filesystem::path& recording,
                                const std::filesystem::path& log);

}  // namespace ihm
