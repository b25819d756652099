#pragma once
// The SHA-256 of a file (FIPS 180-4, by GNU Nettle), as 64 lower-case
// hex digits: what a model's provenance records of the log it came from.
#include <string>

namespace resotherm::io {

// Throws DataError if the file cannot be read.
std::string sha256_hex_of_file(const std::string& path);

}  // namespace resotherm::io
