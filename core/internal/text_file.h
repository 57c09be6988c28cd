#pragma once
#include <filesystem>
#include <string>

namespace ihm::internal {

// The whole file as bytes; throws InputError("cannot open <what> file") when unreadable.
std::string ReadTextFile(const std::filesystem::path& file, const std::string& what);
// Writes through a temporary file and renames it, so a failed write never leaves half a file.
void WriteTextFile(const std::filesystem::path& file, const std::string& text);

}  // namespace ihm::internal
