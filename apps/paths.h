#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace ihm::apps {

// The folder that holds scenes/ and data/: $IHMBENCH_ROOT if set, else the current directory
// when it has scenes/, else the source tree this binary was built from.
std::filesystem::path DataRoot();

// Whether `text` is well-formed UTF-8: records and logs are JSON, which holds nothing else, so a
// path that is not (a Latin-1 file name, say) is refused as input rather than failing mid-write.
bool IsValidUtf8(const std::string& text);

// Expands each argument: a directory contributes every *.json below it (sorted), a file itself.
// A path that does not exist throws InputError naming it.
std::vector<std::filesystem::path> ExpandJsonPaths(const std::vector<std::string>& arguments);

// `folder / relative` for an output named after data (a task's name, an object's id), refused
// with an InputError naming `where` and `field` when `relative` is absolute or climbs out ("..").
std::filesystem::path FileInFolder(const std::filesystem::path& folder, const std::string& relative,
                                   const std::string& where, const std::string& field);

// Creates `folder` and its parents for a command's outputs, before any work: throws InputError
// naming `flag` (e.g. "--out") when it cannot be created or written into.
void MakeOutputFolder(const std::filesystem::path& folder, const std::string& flag);
// The same for a file to be written: its folder is made; a folder in its place, or an existing
// file that cannot be written, throws.
void CheckOutputFile(const std::filesystem::path& file, const std::string& flag);

}  // namespace ihm::apps
