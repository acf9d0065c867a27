// SHA-256 against the FIPS 180-2 examples (Appendix B: "abc", the 448-bit message, a million
// 'a') and the padding's edge lengths (55, 56, 63, 64, 119, 120 bytes: one or two padding
// blocks), those digests from coreutils' sha256sum.

#include "sphdrp/common/sha256.hpp"

#include <gtest/gtest.h>

#include <string>

using sphdrp::is_sha256_hex;
using sphdrp::sha256_hex;

TEST(Sha256, Fips180_2Examples) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, PaddingEdges) {
  EXPECT_EQ(sha256_hex(std::string(55, 'a')), "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
  EXPECT_EQ(sha256_hex(std::string(56, 'a')), "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
  EXPECT_EQ(sha256_hex(std::string(63, 'a')), "7d3e74a05d7db15bce4ad9ec0658ea98e3f06eeecf16b4c6fff2da457ddc2f34");
  EXPECT_EQ(sha256_hex(std::string(64, 'a')), "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
  EXPECT_EQ(sha256_hex(std::string(119, 'a')), "31eba51c313a5c08226adf18d4a359cfdfd8d2e816b13f4af952f7ea6584dcfb");
  EXPECT_EQ(sha256_hex(std::string(120, 'a')), "2f3d335432c70b580af0e8e1b3674a7c020d683aa5f73aaaedfdc55af904c21c");
}

TEST(Sha256, BytesAboveSevenBitsAndTheHexCheck) {
  const std::string bytes = {'\xff', '\x00', '\x80'};
  EXPECT_EQ(sha256_hex(bytes), "ef192b7af54e943f206ab27075ec1805384c972c9959fc5820f1fa7d5268fcef");  // sha256sum
  EXPECT_NE(sha256_hex(bytes), sha256_hex(std::string({'\xff', '\x00', '\x81'})));
  EXPECT_TRUE(is_sha256_hex(sha256_hex("abc")));
  EXPECT_TRUE(is_sha256_hex("BA7816BF8F01CFEA414140DE5DAE2223B00361A396177A9CB410FF61F20015AD"));
  EXPECT_FALSE(is_sha256_hex("ba7816bf"));
  EXPECT_FALSE(is_sha256_hex(std::string(64, 'g')));
}
