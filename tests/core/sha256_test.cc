#include "core/sha256.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace ihm {
namespace {

// FIPS 180-4 / NIST example digests.
TEST(Sha256, KnownDigests) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PiecesHashAsTheWhole) {
  const std::string text(1000, 'x');
  Sha256 h;
  for (std::size_t i = 0; i < text.size(); i += 37) h.Update(text.substr(i, 37));
  EXPECT_EQ(h.HexDigest(), Sha256Hex(text));
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "ihm_sha256.txt";
  std::ofstream(file, std::ios::binary) << text;
  EXPECT_EQ(Sha256OfFile(file), Sha256Hex(text));
}

}  // namespace
}  // namespace ihm
