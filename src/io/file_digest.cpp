#include "resotherm/io/file_digest.hpp"

#include <fmt/core.h>
#include <nettle/sha2.h>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include "resotherm/io/data_error.hpp"

namespace resotherm::io {

std::string sha256_hex_of_file(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) throw DataError(fmt::format("{}: cannot open to hash it", path));
  sha256_ctx ctx;
  sha256_init(&ctx);
  std::vector<std::uint8_t> buffer(1 << 20);
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), file.get())) > 0) sha256_update(&ctx, n, buffer.data());
  if (std::ferror(file.get())) throw DataError(fmt::format("{}: read error while hashing it", path));
  std::uint8_t digest[SHA256_DIGEST_SIZE];
  sha256_digest(&ctx, SHA256_DIGEST_SIZE, digest);
  static const char hex[] = "0123456789abcdef";
  std::string out;
  for (const std::uint8_t byte : digest) {
    out += hex[byte >> 4];
    out += hex[byte & 15];
  }
  return out;
}

}  // namespace resotherm::io
