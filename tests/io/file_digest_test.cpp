// io::sha256_hex_of_file against the FIPS 180-4 / NIST CSRC example values.
#include "resotherm/io/file_digest.hpp"

#include <gtest/gtest.h>

#include "resotherm/io/data_error.hpp"
#include "support/cli.hpp"

namespace {

using resotherm::io::sha256_hex_of_file;

TEST(FileDigest, MatchesTheNistExampleDigests) {
  const auto dir = resotherm::test::scratch_dir();
  resotherm::test::write_file(dir / "abc", "abc");
  resotherm::test::write_file(dir / "empty", "");
  resotherm::test::write_file(dir / "two_blocks", "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq");
  EXPECT_EQ(sha256_hex_of_file((dir / "abc").string()),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex_of_file((dir / "empty").string()),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex_of_file((dir / "two_blocks").string()),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_THROW(sha256_hex_of_file((dir / "missing").string()), resotherm::io::DataError);
}

}  // namespace
