#pragma once
// SHA-256 (FIPS 180-4), for the hashes a sweep's manifest keeps of its inputs.
#include <cstdint>
#include <filesystem>
#include <string>

namespace ihm {

class Sha256 {
 public:
  Sha256();
  void Update(const void* data, std::size_t size);
  void Update(const std::string& text) { Update(text.data(), text.size()); }
  // The digest as 64 lowercase hex digits; the object is spent afterwards.
  std::string HexDigest();

 private:
  void Block(const std::uint8_t* block);

  std::uint32_t state_[8];
  std::uint8_t buffer_[64];
  std::size_t buffered_ = 0;
  std::uint64_t bytes_ = 0;
};

std::string Sha256Hex(const std::string& data);
// Throws InputError naming the file when it cannot be read.
std::string Sha256OfFile(const std::filesystem::path& file);

}  // namespace ihm
