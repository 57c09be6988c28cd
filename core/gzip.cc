#include "core/gzip.h"

#include <zlib.h>

#include <array>
#include <fstream>
#include <iterator>
#include <streambuf>
#include <vector>

#include "core/input_error.h"
#include "core/input_file.h"

namespace ihm {

void GzipFile(const std::filesystem::path& source, const std::filesystem::path& target) {
  std::ifstream in(source, std::ios::binary);
  if (!in) throw InputError(source.string(), "", "cannot read");
  // Level 1: a log compresses about 6× in a third of the time level 6 takes.
  gzFile out = gzopen(target.string().c_str(), "wb1");
  if (out == nullptr) throw InputError(target.string(), "", "cannot write");
  std::vector<char> chunk(1 << 16);
  bool ok = true;
  while (in && ok) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto n = static_cast<unsigned>(in.gcount());
    ok = n == 0 || gzwrite(out, chunk.data(), n) == static_cast<int>(n);
  }
  if (gzclose(out) != Z_OK || !ok)
    throw InputError(target.string(), "", "cannot write the compressed file");
}

GzipOutputFile::GzipOutputFile(const std::filesystem::path& file)
    : file_(file.string()), gz_(gzopen(file_.c_str(), "wb1")) {
  if (gz_ == nullptr) throw InputError(file_, "", "cannot write");
}

GzipOutputFile::~GzipOutputFile() {
  if (gz_ != nullptr) gzclose(static_cast<gzFile>(gz_));
}

void GzipOutputFile::Write(const std::string& bytes) {
  if (bytes.empty()) return;
  if (gzwrite(static_cast<gzFile>(gz_), bytes.data(), static_cast<unsigned>(bytes.size())) <= 0)
    throw InputError(file_, "", "write failed");
}

void GzipOutputFile::Close() {
  const int status = gzclose(static_cast<gzFile>(gz_));
  gz_ = nullptr;
  if (status != Z_OK) throw InputError(file_, "", "write failed");
}

// A std::streambuf over zlib's gzread, one 64 KiB chunk at a time.
class GzipInputStream::Buffer : public std::streambuf {
 public:
  explicit Buffer(const std::filesystem::path& file) {
    RequireRegularFile(file, "gzip");
    std::ifstream probe(file, std::ios::binary);
    unsigned char magic[2] = {0, 0};
    probe.read(reinterpret_cast<char*>(magic), 2);
    if (!probe || magic[0] != 0x1f || magic[1] != 0x8b)
      throw InputError(file.string(), "", "not a gzip file");
    in_ = gzopen(file.string().c_str(), "rb");
    if (in_ == nullptr) throw InputError(file.string(), "", "cannot open");
  }
  ~Buffer() override { gzclose(in_); }

  std::string error;
  bool cut_short = false;

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    if (done_) return traits_type::eof();
    const int n = gzread(in_, chunk_.data(), static_cast<unsigned>(chunk_.size()));
    if (n <= 0) return Finish();
    total_ += static_cast<std::uintmax_t>(n);
    if (total_ > kMaxInputBytes) {
      error = "decompresses to more than the " + std::to_string(kMaxInputBytes >> 20) +
              " MiB a log may hold";
      done_ = true;
      return traits_type::eof();
    }
    setg(chunk_.data(), chunk_.data(), chunk_.data() + n);
    return traits_type::to_int_type(*gptr());
  }

 private:
  // The end of the stream: Z_BUF_ERROR means it stops before its end (a copy cut short);
  // anything else but a clean end is not gzip.
  int_type Finish() {
    done_ = true;
    int code = Z_OK;
    const std::string message = gzerror(in_, &code);
    if (code == Z_BUF_ERROR) cut_short = true;
    if (code != Z_OK && code != Z_STREAM_END && code != Z_BUF_ERROR)
      error = "not a valid gzip stream (" + message + ")";
    return traits_type::eof();
  }

  gzFile in_ = nullptr;
  std::array<char, 1 << 16> chunk_{};
  std::uintmax_t total_ = 0;
  bool done_ = false;
};

GzipInputStream::GzipInputStream(const std::filesystem::path& file)
    : std::istream(nullptr), buffer_(std::make_unique<Buffer>(file)) {
  rdbuf(buffer_.get());
}

GzipInputStream::~GzipInputStream() = default;

const std::string& GzipInputStream::error() const { return buffer_->error; }
bool GzipInputStream::cut_short() const { return buffer_->cut_short; }

std::string ReadGzipFile(const std::filesystem::path& file, bool* truncated) {
  GzipInputStream in(file);
  std::string out(std::istreambuf_iterator<char>(in), {});
  if (!in.error().empty()) throw InputError(file.string(), "", in.error());
  if (truncated != nullptr) *truncated = in.cut_short();
  return out;
}

}  // namespace ihm
