#pragma once
// Typed, path-aware access to a parsed JSON document: every failure throws InputError naming the
// file, the dotted field path (e.g. "initial.hand_pose.position[2]") and the offending value.
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/pose.h"

namespace ihm::internal {

using Json = nlohmann::ordered_json;

// Parses one JSON document from text; `file` names it in messages.
Json ParseJson(const std::string& text, const std::string& file);
// Reads and parses a whole file.
Json ReadJsonFile(const std::filesystem::path& file);

// Checks a "format" field such as "ihmbench.task/1" against the expected family and major version.
void CheckFormat(const Json& doc, const std::string& family, int major, const std::string& file);

class JsonNode {
 public:
  JsonNode(const Json& value, std::string file, std::string path = "");

  const Json& json() const { return *value_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }

  bool Has(const std::string& key) const;
  // A required member; throws when absent (or when this node is not an object).
  JsonNode At(const std::string& key) const;
  // An optional member: nullopt when absent or JSON null.
  std::optional<JsonNode> Find(const std::string& key) const;
  std::vector<JsonNode> Elements() const;  // requires an array
  // Refuses a member not in `known` (see core/json_keys.h); a no-op unless this is an object.
  void ExpectKeys(std::initializer_list<std::string_view> known) const;

  double Number() const;  // a finite number
  double PositiveNumber() const;
  double NonNegativeNumber() const;
  double ShareNumber() const;  // in (0, 1]: a share, as an error reduction per step
  int Int() const;
  bool Bool() const;
  std::string String() const;
  std::string NonEmptyString() const;
  Eigen::Vector3d Vec3() const;
  // {"position": [x, y, z], "orientation_wxyz": [w, x, y, z]}; the quaternion must have unit
  // norm within kUnitQuatTolerance and is normalised.
  Pose PoseValue() const;

  [[noreturn]] void Fail(const std::string& problem) const;

 private:
  JsonNode Child(const Json& value, const std::string& suffix) const;
  void Expect(bool ok, const char* what) const;

  const Json* value_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
};

// |‖q‖ − 1| allowed in files before normalising: quaternions typed with two decimals (as people
// copy them from a tracker's display) are off by up to 0.01; anything further is a mistake.
inline constexpr double kUnitQuatTolerance = 1e-2;

// Whether PoseValue would read `X` back as written: finite, its quaternion unit within
// kUnitQuatTolerance (a diverged world's poses are neither). The writers leave out what is not.
bool ReadablePose(const Pose& X);

// {"position": [...], "orientation_wxyz": [...]}.
Json PoseToJson(const Pose& pose);
Json Vec3ToJson(const Eigen::Vector3d& v);

}  // namespace ihm::internal
