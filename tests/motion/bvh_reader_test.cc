#include "gaitspace/motion/bvh_reader.h"

#include <cctype>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace gaitspace::motion {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr const char* kValid = R"(HIERARCHY
ROOT Hips
{
	OFFSET 0 90 0
	CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
	JOINT Left Leg
	{
		OFFSET 10 -40 0
		CHANNELS 3 Zrotation Yrotation Xrotation
		End Site
		{
			OFFSET 0 0 0
		}
	}
}
MOTION
Frames: 2
Frame Time: 0.0333333
1 90 3 10 20 30 -5 6 +7
1.5 91 3.5 11 21 31 -6 7 8e-1
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// Parses text that must fail; checks the one-line "name:LINE: what" form and returns the line.
int ExpectError(const std::string& text, const std::string& needle) {
  Expected<BvhDocument> doc = ParseBvh(text, "clip.bvh");
  EXPECT_FALSE(doc.ok()) << "accepted input that should fail with '" << needle << "'";
  if (doc.ok()) return -1;
  const std::string& e = doc.error();
  EXPECT_THAT(e, Not(HasSubstr("\n"))) << e;
  // "clip.bvh:" then the line number then ": ".
  const std::string prefix = "clip.bvh:";
  size_t digits = 0;
  while (prefix.size() + digits < e.size() && std::isdigit(static_cast<unsigned char>(e[prefix.size() + digits]))) ++digits;
  const bool located = e.rfind(prefix, 0) == 0 && digits > 0 && e.compare(prefix.size() + digits, 2, ": ") == 0;
  EXPECT_TRUE(located) << e;
  EXPECT_THAT(e, HasSubstr(needle)) << "message '" << e << "' lacks '" << needle << "'";
  return located ? std::stoi(e.substr(prefix.size(), digits)) : -1;
}

TEST(BvhReaderTest, ParsesHierarchyAndMotion) {
  Expected<BvhDocument> doc = ParseBvh(kValid, "clip.bvh");
  ASSERT_TRUE(doc.ok()) << doc.error();
  const Skeleton& sk = doc->skeleton;
  ASSERT_EQ(sk.num_joints(), 3);
  EXPECT_EQ(sk.joint(1).name, "Left Leg");  // names may contain spaces
  EXPECT_EQ(sk.joint(1).parent, 0);
  EXPECT_TRUE(sk.joint(2).end_site);
  EXPECT_EQ(sk.joint(1).offset, Eigen::Vector3d(10, -40, 0));
  EXPECT_EQ(sk.joint(1).channels, (std::vector<Channel>{Channel::kZrotation, Channel::kYrotation, Channel::kXrotation}));
  EXPECT_EQ(sk.num_channels(), 9);
  EXPECT_EQ(doc->clip.num_frames, 2);
  EXPECT_DOUBLE_EQ(doc->clip.frame_time, 0.0333333);
  EXPECT_DOUBLE_EQ(doc->clip.at(0, 8), 7.0);  // '+7'
  EXPECT_DOUBLE_EQ(doc->clip.at(1, 8), 0.8);
}

TEST(BvhReaderTest, AcceptsCrLfAndBlankLinesBetweenRows) {
  std::string text;
  for (const char c : std::string(kValid)) text += c == '\n' ? std::string("\r\n") : std::string(1, c);
  text = Replace(text, "1.5 91", "\r\n1.5 91");
  Expected<BvhDocument> doc = ParseBvh(text, "clip.bvh");
  ASSERT_TRUE(doc.ok()) << doc.error();
  EXPECT_EQ(doc->clip.num_frames, 2);
}

TEST(BvhReaderTest, AcceptsZeroFramesAndSeveralRoots) {
  std::string text = Replace(kValid, "Frames: 2", "Frames: 0");
  text = text.substr(0, text.find("1 90 3"));
  ASSERT_TRUE(ParseBvh(text, "x").ok());
  std::string two_roots = Replace(kValid, "MOTION", "ROOT Prop\n{\nOFFSET 0 0 0\nCHANNELS 1 Yrotation\n}\nMOTION");
  two_roots = Replace(two_roots, "-5 6 +7", "-5 6 +7 1");
  two_roots = Replace(two_roots, "-6 7 8e-1", "-6 7 8e-1 2");
  Expected<BvhDocument> doc = ParseBvh(two_roots, "x");
  ASSERT_TRUE(doc.ok()) << doc.error();
  EXPECT_EQ(doc->skeleton.joint(3).parent, -1);
}

TEST(BvhReaderTest, RejectsEveryClassOfBadInput) {
  const std::string v = kValid;
  // Truncated file, in the hierarchy and in the motion.
  ExpectError(v.substr(0, v.find("JOINT")), "end of file");
  ExpectError(v.substr(0, v.find("8e-1")), "row has 8 values, expected 9");
  ExpectError(v.substr(0, v.find("1.5 91")), "more than the rest of the file can hold");
  // Unbalanced braces.
  ExpectError(Replace(v, "}\nMOTION", "MOTION"), "unbalanced braces");
  ExpectError(Replace(v, "}\nMOTION", "}\n}\nMOTION"), "unbalanced braces");
  // Rows with the wrong number of values.
  EXPECT_EQ(ExpectError(Replace(v, "-5 6 +7", "-5 6"), "row has 8 values, expected 9"), 19);
  ExpectError(Replace(v, "-5 6 +7", "-5 6 7 8"), "row has 10 values");
  // Non-numeric and non-finite values.
  EXPECT_EQ(ExpectError(Replace(v, "-6 7 8e-1", "-6 seven 8"), "'seven' is not a number"), 20);
  ExpectError(Replace(v, "-6 7 8e-1", "-6 nan 8"), "not finite");
  ExpectError(Replace(v, "-6 7 8e-1", "-6 inf 8"), "not finite");
  ExpectError(Replace(v, "-6 7 8e-1", "-6 1e999 8"), "out of range");
  ExpectError(Replace(v, "OFFSET 10 -40 0", "OFFSET 10 x 0"), "OFFSET value 'x'");
  ExpectError(Replace(v, "OFFSET 10 -40 0", "OFFSET 10 nan 0"), "not finite");
  // Frame Time zero, negative, or not a number.
  ExpectError(Replace(v, "0.0333333", "0"), "Frame Time must be positive");
  ExpectError(Replace(v, "0.0333333", "-0.1"), "Frame Time must be positive");
  ExpectError(Replace(v, "0.0333333", "fast"), "Frame Time 'fast'");
  // Frames count not equal to the rows.
  ExpectError(Replace(v, "Frames: 2", "Frames: 3"), "declared but the file has 2 rows");
  ExpectError(Replace(v, "Frames: 2", "Frames: 1"), "more rows than Frames: 1");
  ExpectError(Replace(v, "Frames: 2", "Frames: -1"), "not a non-negative whole number");
  // Unknown channel name and a bad channel count.
  ExpectError(Replace(v, "Zrotation Yrotation Xrotation", "Zrotation Yrotation Wrotation"), "unknown channel 'Wrotation'");
  ExpectError(Replace(v, "CHANNELS 3", "CHANNELS 9"), "CHANNELS count '9'");
  // Duplicate joint names.
  ExpectError(Replace(v, "JOINT Left Leg", "JOINT Hips"), "duplicate joint name 'Hips'");
  // Empty hierarchy, empty file.
  ExpectError("HIERARCHY\nMOTION\nFrames: 0\nFrame Time: 0.1\n", "empty HIERARCHY");
  ExpectError("", "empty file");
  // Absurd declared frame count: rejected before allocating.
  ExpectError(Replace(v, "Frames: 2", "Frames: 2000000000"), "more than the rest of the file can hold");
  ExpectError(Replace(v, "Frames: 2", "Frames: 99999999999999999999"), "not a non-negative whole number");
  // Binary garbage.
  std::string garbage = "\x7f" "ELF\x01\x02";
  garbage += std::string(3, '\0');
  garbage += "\xff\xfe";
  ExpectError(garbage, "not a BVH file");
  ExpectError(Replace(v, "-6 7 8e-1", std::string("-6 \x01\x02 8", 8)), "is not a number");
  // Structure.
  ExpectError(Replace(v, "JOINT Left Leg\n", "JOINT\n"), "JOINT without a name");
  ExpectError(Replace(v, "ROOT Hips", "JOINT Hips"), "JOINT outside any ROOT");
  ExpectError(Replace(v, "MOTION", "BOGUS"), "unexpected 'BOGUS'");
  ExpectError(Replace(v, "Frame Time:", "Frame Rate:"), "expected 'Time:'");
}

TEST(BvhReaderTest, ReadBvhFileNamesAMissingFile) {
  Expected<BvhDocument> doc = ReadBvhFile("/nonexistent/walk.bvh");
  ASSERT_FALSE(doc.ok());
  EXPECT_THAT(doc.error(), HasSubstr("/nonexistent/walk.bvh: cannot open")) << doc.error();
}

TEST(BvhReaderTest, DeepNestingDoesNotRecurse) {
  // 4000 nested joints parse without stack growth; one more than the limit is an error.
  auto nested = [](int depth) {
    std::string t = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
    for (int i = 1; i < depth; ++i) t += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\nCHANNELS 0\n";
    for (int i = 0; i < depth; ++i) t += "}\n";
    return t + "MOTION\nFrames: 1\nFrame Time: 0.01\n0\n";
  };
  EXPECT_TRUE(ParseBvh(nested(4000), "deep").ok());
  EXPECT_FALSE(ParseBvh(nested(kMaxBvhJoints + 1), "deep").ok());
}

}  // namespace
}  // namespace gaitspace::motion
