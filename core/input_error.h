#pragma once
#include <stdexcept>
#include <string>

namespace ihm {

// The one error type for bad input (files, flags, recordings). Its message is a single line
// naming the file, the field and what is wrong with its value:
//   scenes/tasks/x.json: field 'initial.hand_pose.orientation_wxyz': not a unit quaternion
//   (norm 1.2)
// Only apps/ and tests catch it; the CLI prints what() and exits 2.
class InputError : public std::runtime_error {
 public:
  // `field` may be empty when the problem concerns the whole file (e.g. unreadable JSON).
  InputError(const std::string& file, const std::string& field, const std::string& problem);

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  std::string field_;
};

}  // namespace ihm
