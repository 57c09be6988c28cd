#pragma once
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/gzip.h"
#include "core/pose.h"

namespace ihm {

class GzipInputStream;

inline constexpr const char* kLogFormat = "ihmbench.log/1";
// The protocol's initial and final holds (paper Sec. II-E): what a trial runs and a log's header
// says its holds should be, whatever a rule stress test shortens them to.
inline constexpr double kProtocolHold_s = 5.0;
// The most contacts one step may list: a simulated grasp has tens, a tactile recording hundreds;
// tens of thousands would take gigabytes to check and draw.
inline constexpr std::size_t kMaxLogContactsPerStep = 4096;
// The longest line a log may have: a step of 4096 contacts is about 1 MiB.
inline constexpr std::size_t kMaxLogLineBytes = std::size_t(16) << 20;

enum class BodyRole { kObject, kHand, kFixture, kGround };
const char* BodyRoleName(BodyRole role);

// One solid of a body's visible geometry, in the body frame B (optional in a log; renderers
// draw it, the rule checker ignores it). Exactly one of the three kinds.
struct ShapePart {
  enum class Kind { kBox, kCylinder, kMesh };
  Kind kind = Kind::kBox;
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();  // kBox: full extents
  double cylinder_diameter_m = 0.0;                      // kCylinder: along the part's z
  double cylinder_length_m = 0.0;
  std::string mesh_file;  // kMesh: a file assimp reads
  Pose X_BS;              // the part's frame S in the body frame
};

// Every body that can touch the object, declared once in the header.
struct LogBody {
  std::string name;  // e.g. "hand0/finger_left"
  BodyRole role = BodyRole::kObject;
  int hand = -1;                   // hand index for kHand, -1 otherwise
  std::vector<ShapePart> shape;    // "shape": what the body looks like; empty when unknown
  std::optional<Pose> X_WB_fixed;  // "pose": where a body that never moves is (fixtures)
};

struct LogHeader {
  std::string task;
  std::string engine;
  double dt_s = 0.0;
  double hold_s = kProtocolHold_s;
  std::vector<LogBody> bodies;
  nlohmann::ordered_json extra = nlohmann::ordered_json::object();

  // nullptr when no body has that name.
  const LogBody* FindBody(const std::string& name) const;
};

enum class Phase { kSetup, kHoldInitial, kExecute, kHoldFinal };
const char* PhaseName(Phase phase);

struct GripperState {
  int hand = 0;
  double width_m = 0.0;
  double force_n = 0.0;
};

// A contact between bodies a and b: point and normal in the world frame, normal force in N.
struct LogContact {
  std::string a;
  std::string b;
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();
  double normal_force_n = 0.0;
};

// A hardware limit that held a hand's command back in a step: what the command asked for and
// what the limit allows, in the limit's unit. Limits: "speed", "accel", "jerk" (m/s, m/s², m/s³
// of the hand frame's origin), "angular_speed", "angular_accel", "angular_jerk" (rad/s, rad/s²,
// rad/s³), "reach" (m from the arm's base), "finger_speed" (m/s of the pads' distance: the drive
// runs at its top speed), "min_force", "max_force" (N of grip).
struct LogLimit {
  int hand = 0;
  std::string limit;
  double asked = 0.0;
  double allowed = 0.0;
};

// One recorded step. Poses are world poses X_WB of the bodies listed (not necessarily all).
struct LogStep {
  double t_s = 0.0;
  Phase phase = Phase::kSetup;
  std::map<std::string, Pose> X_WB;
  std::vector<GripperState> grippers;
  std::vector<LogContact> contacts;
  std::vector<LogLimit> limited;  // "limited": written only when a limit held a command back
  nlohmann::ordered_json extra = nlohmann::ordered_json::object();
};

// Streams an ihmbench.log/1 file: the header on open, then one step per Next(). Every line is
// checked (names declared in the header, finite numbers, unit quaternions, time never going
// back); a bad line throws InputError naming "file:line" and the field. A last line cut short
// (no newline and not parseable, as when a writer was killed) ends the stream instead, and
// truncated_last_line() says so: the steps before it stay usable.
class LogReader {
 public:
  explicit LogReader(const std::filesystem::path& file);
  // Reads from a stream already open (e.g. a log in memory); `name` stands for the file in
  // messages.
  LogReader(std::unique_ptr<std::istream> in, std::string name);

  const LogHeader& header() const { return header_; }
  // Reads the next step into *step; false at the end of the file.
  bool Next(LogStep* step);
  // The line number of a torn last line, if the stream ended on one.
  std::optional<int> truncated_last_line() const { return truncated_line_; }
  // A gzip log whose stream stops before its end-of-stream trailer: the lines read are whole, but
  // the log's end is missing.
  bool cut_short() const { return cut_short_; }

 private:
  bool ReadLine(std::string* line, bool* ends_with_newline);
  bool EndOfStream();  // false; throws when a gzip stream ended on an error

  void ReadHeader();

  std::string file_;
  std::unique_ptr<std::istream> in_;
  int line_number_ = 0;
  LogHeader header_;
  double last_t_s_ = -1.0;
  std::optional<int> truncated_line_;
  bool cut_short_ = false;
  const GzipInputStream* gzip_ = nullptr;  // in_, when the log is a .gz file
};

// Writes an ihmbench.log/1 file line by line.
// Writes a log, plain or gzip-compressed as it goes (what a sweep keeps: no plain copy to read
// back and compress after the trial).
enum class LogCompression { kNone, kGzip };

class LogWriter {
 public:
  LogWriter(const std::filesystem::path& file, const LogHeader& header,
            LogCompression compression = LogCompression::kNone);
  ~LogWriter();  // writes what is pending
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;
  void Write(const LogStep& step);
  void Close();

 private:
  void Flush();

  std::string file_;
  std::ofstream out_;
  std::unique_ptr<GzipOutputFile> gz_;  // when compressed
  // Lines wait here for a write of 256 KB: the stream writes any line over 1 KB (a step with
  // contacts) straight to the file, one system call a line.
  std::string pending_;
  bool closed_ = false;
};

std::string LogHeaderToJsonLine(const LogHeader& header);
std::string LogStepToJsonLine(const LogStep& step);

}  // namespace ihm
