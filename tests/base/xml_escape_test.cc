// xml_escape.h: the five markup characters become entities, forbidden control characters go,
// tab / newline / return and UTF-8 stay.
#include "gaitspace/base/xml_escape.h"

#include <gtest/gtest.h>

namespace gaitspace::base {
namespace {

TEST(XmlEscapeTest, MarkupAndControlCharacters) {
  EXPECT_EQ(XmlEscape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&apos;");
  EXPECT_EQ(XmlEscape(std::string("x\x01y\x1f", 4) + "\t\n\r"), "xy\t\n\r");
  EXPECT_EQ(XmlEscape("Hüfte"), "Hüfte");
  EXPECT_EQ(XmlEscape(""), "");
}

}  // namespace
}  // namespace gaitspace::base
