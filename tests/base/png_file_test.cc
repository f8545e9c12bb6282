// png_file.h: what is written reads back pixel for pixel; a size that does not match the
// pixels is an error naming the file.
#include "gaitspace/base/png_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test_paths.h"

namespace gaitspace::base {
namespace {

TEST(PngFileTest, RoundTripsPixelsAndRefusesAWrongSize) {
  const int w = 7, h = 3;
  std::vector<unsigned char> rgb(static_cast<size_t>(3 * w * h));
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<unsigned char>((i * 37) % 256);
  const std::string path = gaitspace::testing::TempDir() + "/image.png";
  ASSERT_TRUE(WritePngFile(path, rgb, w, h).ok());
  Expected<RgbImage> back = ReadPngFile(path);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->width, w);
  EXPECT_EQ(back->height, h);
  EXPECT_EQ(back->rgb, rgb);
  Expected<std::string> bytes = EncodePng(rgb, w, h);
  ASSERT_TRUE(bytes.ok());
  EXPECT_EQ(bytes->substr(1, 3), "PNG");

  const Status wrong = WritePngFile(path, rgb, w + 1, h);
  ASSERT_FALSE(wrong.ok());
  EXPECT_THAT(wrong.error(), ::testing::HasSubstr("image.png: image size mismatch"));
  EXPECT_FALSE(ReadPngFile(gaitspace::testing::TempDir() + "/none.png").ok());
}

}  // namespace
}  // namespace gaitspace::base
