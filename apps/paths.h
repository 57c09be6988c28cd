#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace ihm::apps {

// The folder that holds scenes/ and data/: $IHMBENCH_ROOT if set, else the current directory
// when it has scenes/, else the source tree this binary was built from.
std::filesystem::path DataRoot();

// Expands each argument: a directory contributes every *.json below it (sorted), a file itself.
// A path that does not exist throws InputError naming it.
std::vector<std::filesystem::path> ExpandJsonPaths(const std::vector<std::string>& arguments);

}  // namespace ihm::apps
