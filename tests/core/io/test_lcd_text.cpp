// core/io/lcd_text: a text laid out on a character LCD, line by line.
#include "io/lcd_text.hpp"

#include <gtest/gtest.h>

namespace pb {
namespace {

TEST(LcdText, LinesArePaddedCutAndFilled) {
  EXPECT_EQ(lcd_image("COM1 118.250\nNAV1", 16, 2), "COM1 118.250    NAV1            ");
  EXPECT_EQ(lcd_image("", 4, 2), "        ");
  EXPECT_EQ(lcd_image("ABCDEFGH", 4, 2), "ABCD    ");  // a long line does not run onto the next
  EXPECT_EQ(lcd_image("1\n2\n3", 2, 2), "1 2 ");      // lines beyond the display are dropped
}

TEST(LcdText, NonPrintableCharactersAreSpaces) {
  EXPECT_EQ(lcd_line("a\tb\x7f\xc3\xa9", 6), "a b   ");
  EXPECT_EQ(lcd_line("abc", 0), "");
}

}  // namespace
}  // namespace pb
