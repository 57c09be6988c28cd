#pragma once
// What ihmbench agrees to read: a regular file (a FIFO blocks, /dev/zero never ends) of a
// bounded size (a task, scene or log is megabytes; a file of gigabytes is not one of them).
#include <cstdint>
#include <filesystem>
#include <string>

namespace ihm {

// The most bytes a file read whole, or a gzip log once decompressed, may hold: 256 MiB, some ten
// times the log of the longest trial (90 s of execution at 100 Hz with hundreds of contacts).
inline constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t(256) << 20;

// Throws InputError(file, "", ...) unless `file` is a regular file (after symlinks) of at most
// `max_bytes`; `what` names it in the message ("task", "log", "JSON").
void RequireRegularFile(const std::filesystem::path& file, const std::string& what,
                        std::uintmax_t max_bytes = kMaxInputBytes);

}  // namespace ihm
