// base64.h: RFC 4648's test vectors (section 10) and bytes above 0x7f.
#include "gaitspace/base/base64.h"

#include <string_view>
#include <vector>

#include <gtest/gtest.h>

namespace gaitspace::base {
namespace {

std::string Encode(std::string_view s) {
  const std::vector<unsigned char> bytes(s.begin(), s.end());
  return Base64Encode(bytes);
}

TEST(Base64Test, Rfc4648Vectors) {
  EXPECT_EQ(Encode(""), "");
  EXPECT_EQ(Encode("f"), "Zg==");
  EXPECT_EQ(Encode("fo"), "Zm8=");
  EXPECT_EQ(Encode("foo"), "Zm9v");
  EXPECT_EQ(Encode("foob"), "Zm9vYg==");
  EXPECT_EQ(Encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Encode("foobar"), "Zm9vYmFy");
}

TEST(Base64Test, HighBytes) {
  const std::vector<unsigned char> png_magic = {0x89, 'P', 'N', 'G', 0xff, 0xfe};
  EXPECT_EQ(Base64Encode(png_magic), "iVBOR//+");
}

}  // namespace
}  // namespace gaitspace::base
