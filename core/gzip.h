#pragma once
// gzip files (zlib), for the compressed trial logs a sweep keeps.
#include <filesystem>
#include <istream>
#include <memory>
#include <string>

namespace ihm {

// Writes `source` to `target` gzip-compressed. Throws InputError naming the file that failed.
void GzipFile(const std::filesystem::path& source, const std::filesystem::path& target);

// A file written gzip-compressed as it goes (level 1: a log compresses about 6× in a third of the
// time level 6 takes). Throws InputError naming the file when it cannot be opened or written.
class GzipOutputFile {
 public:
  explicit GzipOutputFile(const std::filesystem::path& file);
  ~GzipOutputFile();  // closes what is written, without throwing
  GzipOutputFile(const GzipOutputFile&) = delete;
  GzipOutputFile& operator=(const GzipOutputFile&) = delete;
  void Write(const std::string& bytes);
  void Close();

 private:
  std::string file_;
  void* gz_ = nullptr;  // zlib's gzFile
};

// A .gz file read as a stream, decompressed as it is read: a log of any length in little memory.
// At the end of the stream, error() says why it ended early (a corrupt stream, or more than
// kMaxInputBytes decompressed, core/input_file.h) and cut_short() whether it stopped before its
// end-of-stream trailer (a copy cut short: what was read is good, the rest is missing).
class GzipInputStream : public std::istream {
 public:
  // Throws InputError when the file is not a regular gzip file or cannot be opened.
  explicit GzipInputStream(const std::filesystem::path& file);
  ~GzipInputStream() override;
  GzipInputStream(const GzipInputStream&) = delete;
  GzipInputStream& operator=(const GzipInputStream&) = delete;

  const std::string& error() const;
  bool cut_short() const;

 private:
  class Buffer;
  std::unique_ptr<Buffer> buffer_;
};

// The whole decompressed content of a .gz file. A file cut short yields what could be read and
// sets *truncated. Throws InputError as GzipInputStream does, and for a corrupt stream or one
// that decompresses to more than kMaxInputBytes.
std::string ReadGzipFile(const std::filesystem::path& file, bool* truncated = nullptr);

}  // namespace ihm
