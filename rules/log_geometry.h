#pragma once
// The bodies a log's header gives shapes to, as solids the rule checker can measure: how far the
// object is from any other body at the poses of a step. This is the geometric evidence that the
// checker sets beside the log's own contacts (docs/rules.md).
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/log.h"
#include "core/mesh_distance.h"
#include "core/pose.h"

namespace ihm::rules {

// Where the object and another body come closest.
struct BodyGap {
  double gap_m = 0.0;                                   // negative when the solids overlap
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();    // on the object's surface
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  // into the object
};

class LogGeometry {
 public:
  // Loads every declared shape; a relative mesh path is taken from `log_dir`. Throws InputError
  // naming `log_name` and bodies[i].shape[k].mesh when a mesh is missing or holds no triangles.
  LogGeometry(const LogHeader& header, const std::string& log_name,
              const std::filesystem::path& log_dir);
  ~LogGeometry();
  LogGeometry(const LogGeometry&) = delete;
  LogGeometry& operator=(const LogGeometry&) = delete;

  // Whether the object and `body` both have shapes, so their gap can be measured.
  bool Measures(const std::string& body) const;
  // The bodies other than the object without a shape (all of them when the object has none).
  const std::vector<std::string>& unmeasured() const { return unmeasured_; }
  bool object_has_shape() const { return object_ != nullptr; }

  // The gap between the object at X_WO and `body` at X_WB, or none when they are farther apart
  // than max_m (or `body` cannot be measured).
  std::optional<BodyGap> Gap(const std::string& body, const Pose& X_WO, const Pose& X_WB,
                             double max_m) const;

  struct Solid;

 private:
  std::map<std::string, std::vector<Solid>> solids_;
  const std::vector<Solid>* object_ = nullptr;
  std::vector<std::string> unmeasured_;
};

}  // namespace ihm::rules
