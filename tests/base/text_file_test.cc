// text_file.h: a write replaces the file whole and leaves no temporary; a read is bounded and
// its errors name the file.
#include "gaitspace/base/text_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "test_paths.h"

namespace gaitspace::base {
namespace {

using ::testing::HasSubstr;

TEST(TextFileTest, WriteThenReadIsTheSameBytesAndLeavesNoTemporary) {
  const std::string path = gaitspace::testing::TempDir() + "/text_file.txt";
  const std::string bytes("line one\nzero \0 byte\r\n", 22);
  ASSERT_TRUE(WriteTextFile(path, "an older, longer content that the write replaces whole").ok());
  ASSERT_TRUE(WriteTextFile(path, bytes).ok());
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  Expected<std::string> back = ReadTextFile(path, 1 << 20);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(*back, bytes);
}

TEST(TextFileTest, ErrorsNameTheFile) {
  const std::string path = gaitspace::testing::TempDir() + "/bounded.txt";
  ASSERT_TRUE(WriteTextFile(path, std::string(100, 'x')).ok());
  Expected<std::string> big = ReadTextFile(path, 99);
  ASSERT_FALSE(big.ok());
  EXPECT_THAT(big.error(), HasSubstr("bounded.txt: file is larger than 99 bytes"));
  Expected<std::string> missing = ReadTextFile("/nonexistent/x.txt", 10);
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.error(), HasSubstr("/nonexistent/x.txt: cannot open"));
  const Status unwritable = WriteTextFile("/nonexistent/dir/y.txt", "y");
  ASSERT_FALSE(unwritable.ok());
  EXPECT_THAT(unwritable.error(), HasSubstr("/nonexistent/dir/y.txt: cannot write"));
}

}  // namespace
}  // namespace gaitspace::base
