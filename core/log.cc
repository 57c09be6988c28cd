#include "core/log.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <sstream>

#include "core/gzip.h"
#include "core/input_error.h"
#include "core/input_file.h"
#include "core/internal/json_node.h"
#include "core/internal/log_bodies.h"

namespace ihm {
namespace {

using internal::Json;
using internal::JsonNode;

constexpr std::array<const char*, 4> kRoleNames = {"object", "hand", "fixture", "ground"};
constexpr std::array<const char*, 4> kPhaseNames = {"setup", "hold_initial", "execute",
                                                    "hold_final"};

const std::set<std::string> kHeaderKeys = {"format", "task", "engine", "dt_s", "hold_s", "bodies"};
const std::set<std::string> kStepKeys = {"t", "phase", "poses", "grippers", "contacts", "limited"};

template <std::size_t N>
int IndexOf(const std::array<const char*, N>& names, const std::string& name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (name == names[i]) return static_cast<int>(i);
  }
  return -1;
}

ShapePart ParseShapePart(const JsonNode& node) {
  ShapePart part;
  const int kinds = node.Has("box_m") + node.Has("cylinder_m") + node.Has("mesh");
  if (kinds != 1) node.Fail("a shape part needs exactly one of box_m, cylinder_m or mesh");
  if (const auto box = node.Find("box_m")) {
    part.kind = ShapePart::Kind::kBox;
    part.box_size_m = box->Vec3();
    if ((part.box_size_m.array() <= 0.0).any()) box->Fail("box extents must all be > 0");
  } else if (const auto cylinder = node.Find("cylinder_m")) {
    part.kind = ShapePart::Kind::kCylinder;
    const auto dims = cylinder->Elements();
    if (dims.size() != 2) cylinder->Fail("expected [diameter, length]");
    part.cylinder_diameter_m = dims[0].PositiveNumber();
    part.cylinder_length_m = dims[1].PositiveNumber();
  } else {
    part.kind = ShapePart::Kind::kMesh;
    part.mesh_file = node.At("mesh").NonEmptyString();
  }
  if (const auto pose = node.Find("pose")) part.X_BS = pose->PoseValue();
  return part;
}

Json ShapePartToJson(const ShapePart& part) {
  Json j = Json::object();
  switch (part.kind) {
    case ShapePart::Kind::kBox:
      j["box_m"] = internal::Vec3ToJson(part.box_size_m);
      break;
    case ShapePart::Kind::kCylinder:
      j["cylinder_m"] = {part.cylinder_diameter_m, part.cylinder_length_m};
      break;
    case ShapePart::Kind::kMesh:
      j["mesh"] = part.mesh_file;
      break;
  }
  if (!part.X_BS.IsApprox(Pose(), 0.0)) j["pose"] = internal::PoseToJson(part.X_BS);
  return j;
}

}  // namespace

namespace internal {

std::vector<LogBody> ParseLogBodies(const JsonNode& list) {
  std::vector<LogBody> bodies;
  std::set<std::string> names;
  int objects = 0;
  for (const auto& b : list.Elements()) {
    LogBody body;
    body.name = b.At("name").NonEmptyString();
    if (!names.insert(body.name).second) b.At("name").Fail("duplicate body \"" + body.name + "\"");
    const JsonNode role = b.At("role");
    const int r = IndexOf(kRoleNames, role.String());
    if (r < 0) {
      role.Fail("unknown role \"" + role.String() +
                "\" (expected object, hand, fixture or ground)");
    }
    body.role = static_cast<BodyRole>(r);
    if (body.role == BodyRole::kHand) {
      const JsonNode hand = b.At("hand");
      body.hand = hand.Int();
      if (body.hand < 0) hand.Fail("must be >= 0");
    }
    if (body.role == BodyRole::kObject) ++objects;
    if (const auto shape = b.Find("shape")) {
      for (const auto& part : shape->Elements()) body.shape.push_back(ParseShapePart(part));
    }
    if (const auto pose = b.Find("pose")) body.X_WB_fixed = pose->PoseValue();
    bodies.push_back(body);
  }
  if (objects != 1)
    list.Fail("exactly one body must have role \"object\", found " + std::to_string(objects));
  return bodies;
}

}  // namespace internal

namespace {

LogHeader ParseHeader(const std::string& line, const std::string& where) {
  const Json doc = internal::ParseJson(line, where);
  internal::CheckFormat(doc, "ihmbench.log", 1, where);
  const JsonNode root(doc, where);
  LogHeader h;
  h.task = root.At("task").String();
  h.engine = root.At("engine").String();
  h.dt_s = root.At("dt_s").PositiveNumber();
  if (const auto hold = root.Find("hold_s")) h.hold_s = hold->PositiveNumber();
  h.bodies = internal::ParseLogBodies(root.At("bodies"));
  for (const auto& [key, value] : doc.items()) {
    if (!kHeaderKeys.count(key)) h.extra[key] = value;
  }
  return h;
}

void CheckDeclared(const LogHeader& header, const JsonNode& node, const std::string& name) {
  if (header.FindBody(name) == nullptr)
    node.Fail("body \"" + name + "\" is not declared in the header");
}

LogStep ParseStep(const LogHeader& header, const std::string& line, const std::string& where) {
  const Json doc = internal::ParseJson(line, where);
  const JsonNode root(doc, where);
  if (!doc.is_object()) root.Fail("expected a JSON object");
  LogStep step;
  step.t_s = root.At("t").Number();
  const JsonNode phase = root.At("phase");
  const int p = IndexOf(kPhaseNames, phase.String());
  if (p < 0) {
    phase.Fail("unknown phase \"" + phase.String() +
               "\" (expected setup, hold_initial, execute or hold_final)");
  }
  step.phase = static_cast<Phase>(p);
  if (const auto poses = root.Find("poses")) {
    if (!poses->json().is_object()) poses->Fail("expected an object {body: pose}");
    for (const auto& [name, value] : poses->json().items()) {
      const JsonNode pose(value, where, "poses." + name);
      CheckDeclared(header, pose, name);
      step.X_WB[name] = pose.PoseValue();
    }
  }
  if (const auto grippers = root.Find("grippers")) {
    for (const auto& g : grippers->Elements()) {
      GripperState state;
      state.hand = g.At("hand").Int();
      const bool declared = std::any_of(
          header.bodies.begin(), header.bodies.end(),
          [&](const LogBody& b) { return b.role == BodyRole::kHand && b.hand == state.hand; });
      if (!declared)
        g.At("hand").Fail("no body of hand " + std::to_string(state.hand) +
                          " is declared in the header");
      state.width_m = g.At("width_m").NonNegativeNumber();
      state.force_n = g.At("force_n").Number();
      step.grippers.push_back(state);
    }
  }
  if (const auto contacts = root.Find("contacts")) {
    if (contacts->json().size() > kMaxLogContactsPerStep) {
      contacts->Fail(std::to_string(contacts->json().size()) +
                     " contacts in one step, more than the " +
                     std::to_string(kMaxLogContactsPerStep) + " a log may hold");
    }
    for (const auto& c : contacts->Elements()) {
      LogContact contact;
      contact.a = c.At("a").NonEmptyString();
      CheckDeclared(header, c.At("a"), contact.a);
      contact.b = c.At("b").NonEmptyString();
      CheckDeclared(header, c.At("b"), contact.b);
      if (contact.a == contact.b) c.Fail("a body cannot touch itself (\"" + contact.a + "\")");
      contact.point_W = c.At("point").Vec3();
      contact.normal_W = c.At("normal").Vec3();
      contact.normal_force_n = c.At("normal_force_n").NonNegativeNumber();
      step.contacts.push_back(contact);
    }
  }
  if (const auto limited = root.Find("limited")) {
    for (const auto& l : limited->Elements()) {
      LogLimit limit;
      limit.hand = l.At("hand").Int();
      limit.limit = l.At("limit").NonEmptyString();
      limit.asked = l.At("asked").Number();
      limit.allowed = l.At("allowed").Number();
      step.limited.push_back(limit);
    }
  }
  for (const auto& [key, value] : doc.items()) {
    if (!kStepKeys.count(key)) step.extra[key] = value;
  }
  return step;
}

}  // namespace

const char* BodyRoleName(BodyRole role) { return kRoleNames[static_cast<int>(role)]; }
const char* PhaseName(Phase phase) { return kPhaseNames[static_cast<int>(phase)]; }

const LogBody* LogHeader::FindBody(const std::string& name) const {
  for (const auto& b : bodies) {
    if (b.name == name) return &b;
  }
  return nullptr;
}

LogReader::LogReader(const std::filesystem::path& file) : file_(file.string()) {
  RequireRegularFile(file, "log");
  if (file.extension() == ".gz") {
    // A kept sweep log, decompressed as it is read. A file cut short reads as far as it goes.
    auto gzip = std::make_unique<GzipInputStream>(file);
    gzip_ = gzip.get();
    in_ = std::move(gzip);
  } else {
    in_ = std::make_unique<std::ifstream>(file, std::ios::binary);
  }
  if (!*in_) throw InputError(file_, "", "cannot open log file");
  ReadHeader();
}

LogReader::LogReader(std::unique_ptr<std::istream> in, std::string name)
    : file_(std::move(name)), in_(std::move(in)) {
  ReadHeader();
}

void LogReader::ReadHeader() {
  std::string line;
  bool newline = false;
  if (!ReadLine(&line, &newline)) throw InputError(file_, "", "empty log (no header line)");
  header_ = ParseHeader(line, file_ + ":1");
}

bool LogReader::ReadLine(std::string* line, bool* ends_with_newline) {
  std::streambuf& in = *in_->rdbuf();
  while (true) {
    // By hand rather than std::getline: a line is bounded (a file of one endless line is not a
    // log).
    line->clear();
    int c = in.sbumpc();
    if (c == std::char_traits<char>::eof()) return EndOfStream();
    for (; c != std::char_traits<char>::eof() && c != '\n'; c = in.sbumpc()) {
      line->push_back(static_cast<char>(c));
      if (line->size() > kMaxLogLineBytes) {
        throw InputError(file_ + ":" + std::to_string(line_number_ + 1), "",
                         "a line of more than " + std::to_string(kMaxLogLineBytes >> 20) +
                             " MiB: not a log step");
      }
    }
    ++line_number_;
    *ends_with_newline = c == '\n';
    if (!*ends_with_newline) EndOfStream();
    if (line->find_first_not_of(" \t\r") != std::string::npos) return true;
    if (!*ends_with_newline) return false;
  }
}

bool LogReader::EndOfStream() {
  if (gzip_ != nullptr && !gzip_->error().empty()) throw InputError(file_, "", gzip_->error());
  if (gzip_ != nullptr) cut_short_ = gzip_->cut_short();
  return false;
}

bool LogReader::Next(LogStep* step) {
  std::string line;
  bool newline = false;
  if (truncated_line_ || !ReadLine(&line, &newline)) return false;
  const std::string where = file_ + ":" + std::to_string(line_number_);
  LogStep parsed;
  try {
    parsed = ParseStep(header_, line, where);
  } catch (const InputError&) {
    // A killed writer leaves a last line without its newline: end the stream there.
    if (!newline) {
      truncated_line_ = line_number_;
      return false;
    }
    throw;
  }
  if (parsed.t_s < last_t_s_) {
    throw InputError(where, "t",
                     "time goes back (" + std::to_string(parsed.t_s) + " s after " +
                         std::to_string(last_t_s_) + " s)");
  }
  last_t_s_ = parsed.t_s;
  *step = std::move(parsed);
  return true;
}

std::string LogHeaderToJsonLine(const LogHeader& header) {
  Json j = Json::object();
  j["format"] = kLogFormat;
  j["task"] = header.task;
  j["engine"] = header.engine;
  j["dt_s"] = header.dt_s;
  j["hold_s"] = header.hold_s;
  Json bodies = Json::array();
  for (const auto& b : header.bodies) {
    Json bj = {{"name", b.name}, {"role", BodyRoleName(b.role)}};
    if (b.role == BodyRole::kHand) bj["hand"] = b.hand;
    if (!b.shape.empty()) {
      Json shape = Json::array();
      for (const auto& part : b.shape) shape.push_back(ShapePartToJson(part));
      bj["shape"] = shape;
    }
    if (b.X_WB_fixed) bj["pose"] = internal::PoseToJson(*b.X_WB_fixed);
    bodies.push_back(bj);
  }
  j["bodies"] = bodies;
  for (const auto& [key, value] : header.extra.items()) j[key] = value;
  return j.dump(-1, ' ', false,
                Json::error_handler_t::replace);  // as the trial writer: never throws on bytes
}

namespace {

// The pieces of a step's line, written as nlohmann::json's dump() writes them (the same bytes as
// building the JSON tree and dumping it, without the tree's hundreds of small allocations).
void AppendJson(std::string* out, const Json& value) {
  *out += value.dump(-1, ' ', false, Json::error_handler_t::replace);
}

// A double as dump() writes it: null when not finite, else nlohmann's own shortest round-trip
// digits (the function dump() calls), straight into the line instead of through a string.
void AppendNumber(std::string* out, double value) {
  if (!std::isfinite(value)) {
    *out += "null";
    return;
  }
  std::array<char, 64> digits;
  const char* end = nlohmann::detail::to_chars(digits.data(), digits.data() + digits.size(), value);
  out->append(digits.data(), static_cast<std::size_t>(end - digits.data()));
}

// A string as dump() writes it; a name of printable ASCII needs no escaping, anything else goes
// through dump().
void AppendString(std::string* out, const std::string& text) {
  const bool plain = std::all_of(text.begin(), text.end(), [](char c) {
    return c >= 0x20 && c < 0x7f && c != '"' && c != '\\';
  });
  if (!plain) {
    AppendJson(out, Json(text));
    return;
  }
  *out += '"';
  *out += text;
  *out += '"';
}

// `open`, then each item as `append` writes it, comma-separated, then `close`.
template <typename Items, typename Append>
void AppendList(std::string* out, char open, const Items& items, Append append, char close) {
  *out += open;
  bool first = true;
  for (const auto& item : items) {
    if (!first) *out += ',';
    first = false;
    append(item);
  }
  *out += close;
}

void AppendVec3(std::string* out, const Eigen::Vector3d& v) {
  AppendList(
      out, '[', std::array<double, 3>{v.x(), v.y(), v.z()}, [&](double x) { AppendNumber(out, x); },
      ']');
}

bool Finite(const Pose& X) { return internal::ReadablePose(X); }
bool Finite(const GripperState& g) { return std::isfinite(g.width_m) && std::isfinite(g.force_n); }
bool Finite(const LogContact& c) {
  return c.point_W.allFinite() && c.normal_W.allFinite() && std::isfinite(c.normal_force_n);
}
bool Finite(const LogLimit& l) { return std::isfinite(l.asked) && std::isfinite(l.allowed); }

// The step without what a diverged world made non-finite (a body's pose, a contact): the reader
// refuses nulls where numbers belong, and the trial's record already says it diverged.
LogStep WithoutNonFinite(const LogStep& step) {
  LogStep out = step;
  std::erase_if(out.X_WB, [](const auto& named) { return !Finite(named.second); });
  std::erase_if(out.grippers, [](const GripperState& g) { return !Finite(g); });
  std::erase_if(out.contacts, [](const LogContact& c) { return !Finite(c); });
  std::erase_if(out.limited, [](const LogLimit& l) { return !Finite(l); });
  return out;
}

bool AllFinite(const LogStep& step) {
  return std::all_of(step.X_WB.begin(), step.X_WB.end(),
                     [](const auto& named) { return Finite(named.second); }) &&
         std::all_of(step.grippers.begin(), step.grippers.end(),
                     [](const GripperState& g) { return Finite(g); }) &&
         std::all_of(step.contacts.begin(), step.contacts.end(),
                     [](const LogContact& c) { return Finite(c); }) &&
         std::all_of(step.limited.begin(), step.limited.end(),
                     [](const LogLimit& l) { return Finite(l); });
}

}  // namespace

std::string LogStepToJsonLine(const LogStep& logged) {
  if (!AllFinite(logged)) return LogStepToJsonLine(WithoutNonFinite(logged));
  const LogStep& step = logged;
  std::string out;
  out.reserve(256 + 160 * step.X_WB.size() + 200 * step.contacts.size());
  out += "{\"t\":";
  AppendNumber(&out, step.t_s);
  out += ",\"phase\":";
  AppendString(&out, PhaseName(step.phase));
  out += ",\"poses\":";
  AppendList(
      &out, '{', step.X_WB,
      [&](const auto& named) {
        AppendString(&out, named.first);
        out += ":{\"position\":";
        AppendVec3(&out, named.second.translation());
        out += ",\"orientation_wxyz\":";
        AppendList(
            &out, '[', named.second.quat_wxyz(), [&](double q) { AppendNumber(&out, q); }, ']');
        out += '}';
      },
      '}');
  out += ",\"grippers\":";
  AppendList(
      &out, '[', step.grippers,
      [&](const GripperState& g) {
        out += "{\"hand\":";
        out += std::to_string(g.hand);
        out += ",\"width_m\":";
        AppendNumber(&out, g.width_m);
        out += ",\"force_n\":";
        AppendNumber(&out, g.force_n);
        out += '}';
      },
      ']');
  out += ",\"contacts\":";
  AppendList(
      &out, '[', step.contacts,
      [&](const LogContact& c) {
        out += "{\"a\":";
        AppendString(&out, c.a);
        out += ",\"b\":";
        AppendString(&out, c.b);
        out += ",\"point\":";
        AppendVec3(&out, c.point_W);
        out += ",\"normal\":";
        AppendVec3(&out, c.normal_W);
        out += ",\"normal_force_n\":";
        AppendNumber(&out, c.normal_force_n);
        out += '}';
      },
      ']');
  if (!step.limited.empty()) {
    out += ",\"limited\":";
    AppendList(
        &out, '[', step.limited,
        [&](const LogLimit& l) {
          out += "{\"hand\":";
          out += std::to_string(l.hand);
          out += ",\"limit\":";
          AppendString(&out, l.limit);
          out += ",\"asked\":";
          AppendNumber(&out, l.asked);
          out += ",\"allowed\":";
          AppendNumber(&out, l.allowed);
          out += '}';
        },
        ']');
  }
  for (const auto& [key, value] : step.extra.items()) {
    if (kStepKeys.count(key)) continue;  // never extra
    out += ',';
    AppendJson(&out, Json(key));
    out += ':';
    AppendJson(&out, value);
  }
  out += '}';
  return out;
}

namespace {
constexpr std::size_t kLogFlushBytes = std::size_t{1} << 18;
}  // namespace

LogWriter::LogWriter(const std::filesystem::path& file, const LogHeader& header,
                     LogCompression compression)
    : file_(file.string()) {
  if (compression == LogCompression::kGzip) {
    gz_ = std::make_unique<GzipOutputFile>(file);
  } else {
    out_.open(file, std::ios::binary | std::ios::trunc);
    if (!out_) throw InputError(file_, "", "cannot write log file");
  }
  pending_.reserve(kLogFlushBytes + (std::size_t{1} << 14));
  pending_ += LogHeaderToJsonLine(header);
  pending_ += '\n';
}

LogWriter::~LogWriter() {
  if (!closed_) Flush();  // a trial cut short keeps the steps it logged
}

void LogWriter::Flush() {
  if (gz_) {
    gz_->Write(pending_);
  } else {
    out_.write(pending_.data(), static_cast<std::streamsize>(pending_.size()));
  }
  pending_.clear();
}

void LogWriter::Write(const LogStep& step) {
  pending_ += LogStepToJsonLine(step);
  pending_ += '\n';
  if (pending_.size() >= kLogFlushBytes) Flush();
}

void LogWriter::Close() {
  Flush();
  closed_ = true;
  if (gz_) {
    gz_->Close();
    return;
  }
  out_.close();
  if (out_.fail()) throw InputError(file_, "", "write failed");
}

}  // namespace ihm
