#include "core/gzip.h"

#include <fstream>
#include <vector>

#include <zlib.h>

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
  if (gzclose(out) != Z_OK || !ok) throw InputError(target.string(), "", "cannot write the compressed file");
}

std::string ReadGzipFile(const std::filesystem::path& file, bool* truncated) {
  RequireRegularFile(file, "gzip");
  std::ifstream probe(file, std::ios::binary);
  unsigned char magic[2] = {0, 0};
  probe.read(reinterpret_cast<char*>(magic), 2);
  if (!probe || magic[0] != 0x1f || magic[1] != 0x8b) throw InputError(file.string(), "", "not a gzip file");
  gzFile in = gzopen(file.string().c_str(), "rb");
  if (in == nullptr) throw InputError(file.string(), "", "cannot open");
  std::string out;
  std::vector<char> chunk(1 << 16);
  int n = 0;
  while ((n = gzread(in, chunk.data(), static_cast<unsigned>(chunk.size()))) > 0) {
    if (out.size() + std::uintmax_t(n) > kMaxInputBytes) {
      gzclose(in);
      throw InputError(file.string(), "", "decompresses to more than the " + std::to_string(kMaxInputBytes >> 20) +
                                              " MiB a log may hold");
    }
    out.append(chunk.data(), n);
  }
  int error = Z_OK;
  const std::string message = gzerror(in, &error);
  gzclose(in);
  // Z_BUF_ERROR: the stream stops before its end (a copy cut short); anything else is not gzip.
  if (error != Z_OK && error != Z_STREAM_END && error != Z_BUF_ERROR) {
    throw InputError(file.string(), "", "not a valid gzip stream (" + message + ")");
  }
  if (truncated != nullptr) *truncated = n < 0 || error == Z_BUF_ERROR;
  return out;
}

}  // namespace ihm
