#include "core/common/utf8_text.h"

#include <gtest/gtest.h>

#include <string>

namespace nicobench {
namespace {

TEST(Utf8TextTest, WellFormedTextHasNoInvalidByte) {
  EXPECT_EQ(FirstInvalidUtf8Byte(""), std::nullopt);
  EXPECT_EQ(FirstInvalidUtf8Byte("<robot name='nico'/>"), std::nullopt);
  // 2, 3 and 4 byte sequences at the edges of their ranges: U+0080, U+07FF, U+0800, U+D7FF,
  // U+E000, U+FFFF, U+10000, U+10FFFF.
  EXPECT_EQ(FirstInvalidUtf8Byte("\xc2\x80\xdf\xbf\xe0\xa0\x80\xed\x9f\xbf\xee\x80\x80\xef\xbf\xbf"
                                 "\xf0\x90\x80\x80\xf4\x8f\xbf\xbf"),
            std::nullopt);
}

TEST(Utf8TextTest, ReturnsTheOffsetOfTheFirstBadSequence) {
  EXPECT_EQ(FirstInvalidUtf8Byte("ab\xff"), 2u);                 // never a UTF-8 byte
  EXPECT_EQ(FirstInvalidUtf8Byte("a\x80"), 1u);                  // continuation without a lead
  EXPECT_EQ(FirstInvalidUtf8Byte("a\xc7\xc7"), 1u);              // lead without a continuation
  EXPECT_EQ(FirstInvalidUtf8Byte("x\xf2\x37"), 1u);              // cut off by the end of the text
  EXPECT_EQ(FirstInvalidUtf8Byte("\xc0\xaf"), 0u);               // overlong '/'
  EXPECT_EQ(FirstInvalidUtf8Byte("\xe0\x80\xaf"), 0u);           // overlong, 3 bytes
  EXPECT_EQ(FirstInvalidUtf8Byte("\xed\xa0\x80"), 0u);           // a surrogate, U+D800
  EXPECT_EQ(FirstInvalidUtf8Byte("\xf4\x90\x80\x80"), 0u);       // above U+10FFFF
  EXPECT_EQ(FirstInvalidUtf8Byte(std::string("ab\0c", 4)), 2u);  // a NUL would end the C text
}

}  // namespace
}  // namespace nicobench
