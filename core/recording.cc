#include "core/recording.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "core/csv.h"
#include "core/input_error.h"
#include "core/internal/json_node.h"
#include "core/internal/log_bodies.h"
#include "core/log.h"
#include "core/pose.h"

namespace ihm {
namespace {

using internal::Json;
using internal::JsonNode;

const char* const kColumns[] = {"t_s", "body", "x_m", "y_m", "z_m", "qw", "qx", "qy", "qz"};

struct Sample {
  double t_s;
  Pose X_WB;
};

struct Recording {
  LogHeader header;
  std::filesystem::path poses_file;
  double rate_hz = 100.0;
  double max_gap_s = 0.05;
  // Start times of the phases, in order (setup optional), and the recording's end.
  std::vector<std::pair<Phase, double>> phase_starts;
  double end_s = 0.0;
};

Recording ReadRecording(const std::filesystem::path& file) {
  const std::string name = file.string();
  const Json doc = internal::ReadJsonFile(file);
  internal::CheckFormat(doc, "ihmbench.recording", 1, name);
  const JsonNode root(doc, name);
  root.ExpectKeys(
      {"format", "task", "engine", "poses", "rate_hz", "max_gap_s", "hold_s", "phases", "bodies"});
  Recording r;
  const std::filesystem::path dir = file.parent_path();
  r.header.task = root.At("task").NonEmptyString();
  r.header.engine = root.Find("engine") ? root.At("engine").NonEmptyString() : "recording";
  r.poses_file = dir / root.At("poses").NonEmptyString();
  if (const auto rate = root.Find("rate_hz")) r.rate_hz = rate->PositiveNumber();
  if (r.rate_hz > 10000) root.At("rate_hz").Fail("at most 10000 Hz");
  if (const auto gap = root.Find("max_gap_s")) r.max_gap_s = gap->PositiveNumber();
  if (const auto hold = root.Find("hold_s")) r.header.hold_s = hold->PositiveNumber();
  r.header.dt_s = 1.0 / r.rate_hz;
  r.header.bodies = internal::ParseLogBodies(root.At("bodies"));
  for (auto& body : r.header.bodies) {
    for (auto& part : body.shape) {
      // Absolute in the log, as `ihmbench run` writes them: the log reads from anywhere.
      if (part.kind == ShapePart::Kind::kMesh &&
          std::filesystem::path(part.mesh_file).is_relative())
        part.mesh_file =
            std::filesystem::absolute(dir / part.mesh_file).lexically_normal().string();
    }
  }
  const JsonNode phases = root.At("phases");
  phases.ExpectKeys({"setup", "hold_initial", "execute", "hold_final", "end"});
  for (Phase phase : {Phase::kSetup, Phase::kHoldInitial, Phase::kExecute, Phase::kHoldFinal}) {
    if (phase == Phase::kSetup && !phases.Find(PhaseName(phase))) continue;
    const JsonNode at = phases.At(PhaseName(phase));
    const double t = at.Number();
    if (!r.phase_starts.empty() && t <= r.phase_starts.back().second)
      at.Fail("must come after the phase before it");
    r.phase_starts.emplace_back(phase, t);
  }
  r.end_s = phases.At("end").Number();
  if (r.end_s <= r.phase_starts.back().second) phases.At("end").Fail("must come after hold_final");
  if ((r.end_s - r.phase_starts.front().second) * r.rate_hz > 1e7)
    phases.At("end").Fail("more than 10 million steps at rate_hz");
  r.header.extra["recording"] = {{"file", std::filesystem::absolute(file).string()},
                                 {"poses", std::filesystem::absolute(r.poses_file).string()},
                                 {"rate_hz", r.rate_hz},
                                 {"max_gap_s", r.max_gap_s}};
  return r;
}

// The poses file's samples per body, in time order.
std::map<std::string, std::vector<Sample>> ReadPoses(const Recording& r) {
  const std::string file = r.poses_file.string();
  const std::vector<CsvRow> rows = ReadCsv(r.poses_file);
  if (rows.empty()) throw InputError(file, "", "empty (no header row)");
  const std::vector<std::string>& head = rows.front().fields;
  const std::size_t columns = std::size(kColumns);
  for (std::size_t i = 0; i < columns; ++i) {
    if (i >= head.size() || head[i] != kColumns[i])
      throw InputError(file + ":1", "header",
                       "expected the columns t_s,body,x_m,y_m,z_m,qw,qx,qy,qz");
  }
  std::map<std::string, std::vector<Sample>> samples;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const CsvRow& row = rows[k];
    const std::string where = file + ":" + std::to_string(row.line);
    if (row.fields.size() != columns)
      throw InputError(where, "", "expected " + std::to_string(columns) + " fields");
    const std::string& body = row.fields[1];
    if (r.header.FindBody(body) == nullptr)
      throw InputError(where, "body", "\"" + body + "\" is not one of the recording's bodies");
    double v[9];
    for (std::size_t i = 0; i < columns; ++i) {
      if (i == 1) continue;
      v[i] = ParseNumberList(row.fields[i], 1, where, kColumns[i])[0];
    }
    Eigen::Quaterniond q(v[5], v[6], v[7], v[8]);
    if (std::abs(q.norm() - 1.0) > internal::kUnitQuatTolerance)
      throw InputError(where, "qw", "the quaternion's norm is " + std::to_string(q.norm()));
    auto& list = samples[body];
    if (!list.empty() && v[0] <= list.back().t_s)
      throw InputError(where, "t_s", "not after the body's sample before it");
    list.push_back({v[0], Pose(Eigen::Vector3d(v[2], v[3], v[4]), q.normalized())});
  }
  return samples;
}

// The body's pose at t from its samples, or none in a gap or outside them. *cursor walks the
// samples forward with t.
std::optional<Pose> PoseAt(const std::vector<Sample>& s, double t, double max_gap_s,
                           std::size_t* cursor) {
  while (*cursor + 1 < s.size() && s[*cursor + 1].t_s <= t) ++*cursor;
  const Sample& a = s[*cursor];
  if (t < a.t_s) return std::nullopt;
  if (t == a.t_s) return a.X_WB;
  if (*cursor + 1 >= s.size()) return std::nullopt;
  const Sample& b = s[*cursor + 1];
  if (b.t_s - a.t_s > max_gap_s) return std::nullopt;
  const double u = (t - a.t_s) / (b.t_s - a.t_s);
  return Pose((1 - u) * a.X_WB.translation() + u * b.X_WB.translation(),
              a.X_WB.rotation().slerp(u, b.X_WB.rotation()));
}

Phase PhaseAt(const Recording& r, double t) {
  Phase phase = r.phase_starts.front().first;
  for (const auto& [p, start] : r.phase_starts) {
    if (t >= start) phase = p;
  }
  return phase;
}

}  // namespace

RecordingImport ImportRecording(const std::filesystem::path& recording,
                                const std::filesystem::path& log) {
  const Recording r = ReadRecording(recording);
  const auto samples = ReadPoses(r);
  RecordingImport out;
  out.rate_hz = r.rate_hz;
  std::map<std::string, std::size_t> cursor;
  std::map<std::string, RecordedBody> seen;
  for (const auto& [name, list] : samples) {
    seen[name] = {name, static_cast<int>(list.size()), 0, 0.0};
    for (std::size_t i = 1; i < list.size(); ++i)
      seen[name].longest_gap_s = std::max(seen[name].longest_gap_s, list[i].t_s - list[i - 1].t_s);
  }
  // Steps only where every tracked body has samples: past the ends, a missing pad would read as
  // a release.
  double first_s = -INFINITY, last_s = INFINITY;
  for (const auto& [name, list] : samples) {
    first_s = std::max(first_s, list.front().t_s);
    last_s = std::min(last_s, list.back().t_s);
  }
  const std::filesystem::path partial = log.string() + ".tmp";
  {
    LogWriter writer(partial, r.header);
    const double t0 = r.phase_starts.front().second;
    for (long k = 0;; ++k) {
      LogStep step;
      step.t_s = t0 + k / r.rate_hz;
      if (step.t_s >= r.end_s - 1e-9 || step.t_s > last_s + 1e-9) break;
      if (step.t_s < first_s - 1e-9) continue;
      step.phase = PhaseAt(r, step.t_s);
      for (const auto& [name, list] : samples) {
        if (const auto X = PoseAt(list, step.t_s, r.max_gap_s, &cursor[name])) {
          step.X_WB[name] = *X;
          ++seen[name].steps_posed;
        }
      }
      writer.Write(step);
      ++out.steps;
    }
    writer.Close();
  }
  std::filesystem::rename(partial, log);
  for (auto& [name, body] : seen) out.bodies.push_back(body);
  return out;
}

}  // namespace ihm
