#include "apps/paths.h"

#include <algorithm>
#include <cstdlib>

#include "core/input_error.h"

namespace ihm::apps {

std::filesystem::path DataRoot() {
  if (const char* root = std::getenv("IHMBENCH_ROOT"); root != nullptr && *root != '\0') return root;
  std::error_code ec;
  if (std::filesystem::is_directory("scenes", ec)) return std::filesystem::current_path();
  return IHM_SOURCE_ROOT;
}

std::vector<std::filesystem::path> ExpandJsonPaths(const std::vector<std::string>& arguments) {
  std::vector<std::filesystem::path> files;
  for (const auto& argument : arguments) {
    const std::filesystem::path path(argument);
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
      std::vector<std::filesystem::path> found;
      for (const auto& entry : std::filesystem::recursive_directory_iterator(path)) {
        if (entry.is_regular_file() && entry.path().extension() == ".json") found.push_back(entry.path());
      }
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (std::filesystem::exists(path, ec)) {
      files.push_back(path);
    } else {
      throw InputError(argument, "", "no such file or directory");
    }
  }
  return files;
}

}  // namespace ihm::apps
