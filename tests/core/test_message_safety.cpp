// Text that reaches a JSON line or a one-line message from a file name or a label: any bytes must
// give valid JSON and one line.
#include <cbostm/core/error.hpp>
#include "util/json.hpp"

#include <gtest/gtest.h>

namespace {

TEST(JsonEscape, KeepsValidUtf8AndEscapesControlCharacters) {
  EXPECT_EQ(cbostm::json_escape("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\xaa"), "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\xaa");
  EXPECT_EQ(cbostm::json_escape("a\"b\\c\nd\x01"), "a\\\"b\\\\c\\nd\\u0001");
}

TEST(JsonEscape, ReplacesEachByteOfInvalidUtf8WithTheReplacementCharacter) {
  EXPECT_EQ(cbostm::json_escape("caf\xe9.pcd"), "caf\\ufffd.pcd");               // Latin-1
  EXPECT_EQ(cbostm::json_escape("x\xc3"), "x\\ufffd");                             // truncated
  EXPECT_EQ(cbostm::json_escape("\xc0\xaf"), "\\ufffd\\ufffd");                    // overlong '/'
  EXPECT_EQ(cbostm::json_escape("\xed\xa0\x80"), "\\ufffd\\ufffd\\ufffd");         // a surrogate
  EXPECT_EQ(cbostm::json_escape("\xf4\x90\x80\x80"), "\\ufffd\\ufffd\\ufffd\\ufffd");  // above U+10FFFF
  EXPECT_EQ(cbostm::json_escape("\xff\xfe" "ok"), "\\ufffd\\ufffdok");
}

TEST(OneLine, EscapesControlCharactersOnly) {
  EXPECT_EQ(cbostm::one_line("a\nb.pcd: bad\r\t\x1b[31m\x7f"), "a\\nb.pcd: bad\\r\\t\\x1b[31m\\x7f");
  EXPECT_EQ(cbostm::one_line("caf\xc3\xa9.pcd:3: x"), "caf\xc3\xa9.pcd:3: x");
}

}  // namespace
