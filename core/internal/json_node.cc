#include "core/internal/json_node.h"

#include <cmath>
#include <set>
#include <sstream>
#include <vector>

#include "core/input_error.h"
#include "core/internal/text_file.h"
#include "core/json_keys.h"

namespace ihm::internal {
namespace {

// The value as it appears in the file, shortened for a one-line message.
std::string Shown(const Json& value) {
  std::string text = value.dump();
  if (text.size() > 48) text = text.substr(0, 45) + "...";
  return text;
}

// Refuses a key written twice in one object, which nlohmann would let the last one win: the
// reader would silently take one of two values the author wrote.
class DuplicateKeyGuard {
 public:
  explicit DuplicateKeyGuard(const std::string& file) : file_(&file) {}

  bool operator()(int /*depth*/, nlohmann::json::parse_event_t event, Json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
        frames_.emplace_back(false);
        break;
      case Event::array_start:
        frames_.emplace_back(true);
        break;
      case Event::key: {
        Frame& top = frames_.back();
        top.key = parsed.get<std::string>();
        if (!top.keys.insert(top.key).second) throw InputError(*file_, Path(), "duplicate key");
        break;
      }
      case Event::object_end:
      case Event::array_end:
        frames_.pop_back();
        [[fallthrough]];
      case Event::value:
        if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
        break;
    }
    return true;
  }

 private:
  struct Frame {
    explicit Frame(bool is_array) : array(is_array) {}
    bool array;
    std::size_t index = 0;
    std::string key;
    std::set<std::string> keys;
  };

  std::string Path() const {
    std::string path;
    for (const Frame& f : frames_) {
      path += f.array ? "[" + std::to_string(f.index) + "]" : (path.empty() ? "" : ".") + f.key;
    }
    return path;
  }

  const std::string* file_;
  std::vector<Frame> frames_;
};

}  // namespace

Json ParseJson(const std::string& text, const std::string& file) {
  try {
    return Json::parse(text, DuplicateKeyGuard(file));
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    std::string what = e.what();
    // "[json.exception.parse_error.101] parse error at line 3, column 5: ..." → drop the tag.
    if (const auto pos = what.find("] "); pos != std::string::npos) what = what.substr(pos + 2);
    throw InputError(file, "", "not valid JSON: " + what);
  }
}

Json ReadJsonFile(const std::filesystem::path& file) {
  return ParseJson(ReadTextFile(file, "JSON"), file.string());
}

void CheckFormat(const Json& doc, const std::string& family, int major, const std::string& file) {
  if (!doc.is_object()) throw InputError(file, "", "expected a JSON object at top level");
  const auto it = doc.find("format");
  if (it == doc.end())
    throw InputError(file, "format",
                     "missing (expected \"" + family + "/" + std::to_string(major) + "\")");
  if (!it->is_string()) throw InputError(file, "format", "expected a string, got " + Shown(*it));
  const std::string format = it->get<std::string>();
  const std::string prefix = family + "/";
  if (format.rfind(prefix, 0) != 0) {
    throw InputError(file, "format", "\"" + format + "\" is not a " + family + " file");
  }
  const std::string version = format.substr(prefix.size());
  const std::string major_text = version.substr(0, version.find('.'));
  if (major_text != std::to_string(major)) {
    throw InputError(file, "format",
                     "unsupported version \"" + version + "\" (this ihmbench reads " + family +
                         "/" + std::to_string(major) + ")");
  }
}

JsonNode::JsonNode(const Json& value, std::string file, std::string path)
    : value_(&value),
      file_(std::make_shared<const std::string>(std::move(file))),
      path_(std::move(path)) {}

JsonNode JsonNode::Child(const Json& value, const std::string& suffix) const {
  JsonNode child = *this;
  child.value_ = &value;
  child.path_ = path_ + suffix;
  return child;
}

void JsonNode::Fail(const std::string& problem) const { throw InputError(*file_, path_, problem); }

void JsonNode::Expect(bool ok, const char* what) const {
  if (!ok) Fail(std::string("expected ") + what + ", got " + Shown(*value_));
}

bool JsonNode::Has(const std::string& key) const {
  return value_->is_object() && value_->contains(key);
}

JsonNode JsonNode::At(const std::string& key) const {
  Expect(value_->is_object(), "an object");
  const auto it = value_->find(key);
  const std::string child_path = path_.empty() ? key : path_ + "." + key;
  if (it == value_->end()) throw InputError(*file_, child_path, "missing");
  return Child(*it, path_.empty() ? key : "." + key);
}

std::optional<JsonNode> JsonNode::Find(const std::string& key) const {
  Expect(value_->is_object(), "an object");
  const auto it = value_->find(key);
  if (it == value_->end() || it->is_null()) return std::nullopt;
  return Child(*it, path_.empty() ? key : "." + key);
}

void JsonNode::ExpectKeys(std::initializer_list<std::string_view> known) const {
  RejectUnknownKeys(*value_, known, *file_, path_);
}

std::vector<JsonNode> JsonNode::Elements() const {
  Expect(value_->is_array(), "an array");
  std::vector<JsonNode> out;
  out.reserve(value_->size());
  for (std::size_t i = 0; i < value_->size(); ++i) {
    out.push_back(Child((*value_)[i], "[" + std::to_string(i) + "]"));
  }
  return out;
}

double JsonNode::Number() const {
  Expect(value_->is_number(), "a number");
  const double x = value_->get<double>();
  if (!std::isfinite(x)) Fail("not a finite number: " + Shown(*value_));
  return x;
}

double JsonNode::PositiveNumber() const {
  const double x = Number();
  if (!(x > 0.0)) Fail("must be > 0, got " + Shown(*value_));
  return x;
}

double JsonNode::NonNegativeNumber() const {
  const double x = Number();
  if (x < 0.0) Fail("must be >= 0, got " + Shown(*value_));
  return x;
}

double JsonNode::ShareNumber() const {
  const double x = PositiveNumber();
  if (x > 1.0) Fail("must be <= 1, got " + Shown(*value_));
  return x;
}

int JsonNode::Int() const {
  Expect(
      value_->is_number_integer() || (value_->is_number_float() &&
                                      std::floor(value_->get<double>()) == value_->get<double>() &&
                                      std::abs(value_->get<double>()) < 2e9),
      "an integer");
  return static_cast<int>(value_->get<double>());
}

bool JsonNode::Bool() const {
  Expect(value_->is_boolean(), "true or false");
  return value_->get<bool>();
}

std::string JsonNode::String() const {
  Expect(value_->is_string(), "a string");
  return value_->get<std::string>();
}

std::string JsonNode::NonEmptyString() const {
  std::string s = String();
  if (s.empty()) Fail("must not be empty");
  return s;
}

Eigen::Vector3d JsonNode::Vec3() const {
  Expect(value_->is_array() && value_->size() == 3, "an array of 3 numbers");
  const auto e = Elements();
  return {e[0].Number(), e[1].Number(), e[2].Number()};
}

Pose JsonNode::PoseValue() const {
  Expect(value_->is_object(),
         "a pose {\"position\": [x, y, z], \"orientation_wxyz\": [w, x, y, z]}");
  ExpectKeys({"position", "orientation_wxyz"});
  const Eigen::Vector3d p = At("position").Vec3();
  const JsonNode q_node = At("orientation_wxyz");
  if (!q_node.json().is_array() || q_node.json().size() != 4) {
    q_node.Fail("expected an array of 4 numbers [w, x, y, z], got " + Shown(q_node.json()));
  }
  const auto e = q_node.Elements();
  const std::array<double, 4> q{e[0].Number(), e[1].Number(), e[2].Number(), e[3].Number()};
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::abs(norm - 1.0) > kUnitQuatTolerance) {
    std::ostringstream msg;
    msg << "not a unit quaternion (norm " << norm << ", value " << Shown(q_node.json()) << ")";
    q_node.Fail(msg.str());
  }
  return Pose::FromPositionQuatWxyz(p, {q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm});
}

bool ReadablePose(const Pose& X) {
  return X.translation().allFinite() && X.rotation().coeffs().allFinite() &&
         std::abs(X.rotation().norm() - 1.0) <= kUnitQuatTolerance;
}

Json Vec3ToJson(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json PoseToJson(const Pose& pose) {
  const auto q = pose.quat_wxyz();
  return {{"position", Vec3ToJson(pose.translation())},
          {"orientation_wxyz", Json::array({q[0], q[1], q[2], q[3]})}};
}

}  // namespace ihm::internal
