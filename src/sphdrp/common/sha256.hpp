#pragma once
// SHA-256 (FIPS 180-4) of a byte string, for the record of a run (`sphdrp duct` writes the
// SHA-256 of a kernel file into run.toml and refuses a recorded kernel whose bytes changed).
// None of the project's dependencies offers it; this is the standard's algorithm, tested against
// the FIPS 180-2 examples (tests/common/sha256_test.cpp).

#include <string>
#include <string_view>

namespace sphdrp {

/// The SHA-256 digest of `bytes` as 64 lowercase hexadecimal digits.
[[nodiscard]] std::string sha256_hex(std::string_view bytes);

/// Whether `text` looks like a SHA-256 digest: 64 hexadecimal digits (either case).
[[nodiscard]] bool is_sha256_hex(std::string_view text);

}  // namespace sphdrp
