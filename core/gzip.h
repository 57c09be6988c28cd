#pragma once
// gzip files (zlib), for the compressed trial logs a sweep keeps.
#include <filesystem>
#include <string>

namespace ihm {

// Writes `source` to `target` gzip-compressed. Throws InputError naming the file that failed.
void GzipFile(const std::filesystem::path& source, const std::filesystem::path& target);
// The whole decompressed content of a .gz file. A file cut short yields what could be read and
// sets *truncated. Throws InputError when the file cannot be opened, is not gzip, holds a corrupt
// stream or decompresses to more than kMaxInputBytes.
std::string ReadGzipFile(const std::filesystem::path& file, bool* truncated = nullptr);

}  // namespace ihm
