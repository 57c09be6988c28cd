#include "apps/paths.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "core/input_error.h"

namespace ihm::apps {

std::filesystem::path DataRoot() {
  if (const char* root = std::getenv("IHMBENCH_ROOT"); root != nullptr && *root != '\0')
    return root;
  std::error_code ec;
  if (std::filesystem::is_directory("scenes", ec)) return std::filesystem::current_path();
  return IHM_SOURCE_ROOT;
}

bool IsValidUtf8(const std::string& text) {
  for (std::size_t i = 0; i < text.size();) {
    const auto lead = static_cast<unsigned char>(text[i]);
    const int length = lead < 0x80           ? 1
                       : (lead >> 5) == 0x6  ? 2
                       : (lead >> 4) == 0xe  ? 3
                       : (lead >> 3) == 0x1e ? 4
                                             : 0;
    if (length == 0 || i + length > text.size()) return false;
    for (int k = 1; k < length; ++k) {
      if ((static_cast<unsigned char>(text[i + k]) >> 6) != 0x2) return false;
    }
    i += length;
  }
  return true;
}

std::vector<std::filesystem::path> ExpandJsonPaths(const std::vector<std::string>& arguments) {
  std::vector<std::filesystem::path> files;
  for (const auto& argument : arguments) {
    const std::filesystem::path path(argument);
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
      std::vector<std::filesystem::path> found;
      // Symlinks to folders are not followed (a loop would never end); an unreadable folder is
      // named.
      std::filesystem::recursive_directory_iterator it(path, ec), end;
      for (; !ec && it != end; it.increment(ec)) {
        if (it->path().extension() != ".json") continue;
        std::error_code type_ec;
        const bool regular = it->is_regular_file(type_ec);
        if (type_ec)
          throw InputError(it->path().string(), "",
                           "cannot read: " + type_ec.message());  // a symlink loop, say
        if (!IsValidUtf8(it->path().string()))
          throw InputError(argument, "", "holds a file whose name is not valid UTF-8");
        if (regular) found.push_back(it->path());
      }
      if (ec) throw InputError(argument, "", "cannot list a folder below it: " + ec.message());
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

std::filesystem::path FileInFolder(const std::filesystem::path& folder, const std::string& relative,
                                   const std::string& where, const std::string& field) {
  const std::filesystem::path path(relative);
  bool climbs = relative.empty() || path.is_absolute() || path.has_root_name();
  for (const auto& part : path) climbs = climbs || part == "..";
  if (climbs)
    throw InputError(where, field,
                     "\"" + relative + "\" would be written outside " + folder.string() +
                         ": a name must stay inside it");
  return folder / path;
}

void MakeOutputFolder(const std::filesystem::path& folder, const std::string& flag) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec || !std::filesystem::is_directory(folder, ec)) {
    throw InputError(
        flag, "", "cannot create the folder " + folder.string() + (ec ? ": " + ec.message() : ""));
  }
  if (::access(folder.c_str(), W_OK) != 0) {
    throw InputError(
        flag, "", "cannot write into the folder " + folder.string() + ": " + std::strerror(errno));
  }
}

void CheckOutputFile(const std::filesystem::path& file, const std::string& flag) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw InputError(flag, "", file.string() + " is a folder, expected a file to write");
  const std::filesystem::path folder = file.parent_path().empty() ? "." : file.parent_path();
  MakeOutputFolder(folder, flag);
  if (std::filesystem::exists(file, ec) && ::access(file.c_str(), W_OK) != 0) {
    throw InputError(flag, "", "cannot write " + file.string() + ": " + std::strerror(errno));
  }
}

}  // namespace ihm::apps
