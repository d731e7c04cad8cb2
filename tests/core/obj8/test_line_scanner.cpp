// R0: lines (LF, CRLF), tokens (spaces, tabs), comments, BOM.
#include <gtest/gtest.h>

#include "obj8/line_scanner.hpp"

namespace pb::obj8 {
namespace {

TEST(Obj8LineScanner, R0_LinesEndWithLfOrCrlfAndTokensSplitOnSpacesAndTabs) {
  LineScanner sc("A b\r\n\t\tVT  1\t2 # c\r\n\nlast");
  ASSERT_TRUE(sc.next());
  EXPECT_EQ(sc.first().text, "A");
  std::array<Token, 4> t;
  ASSERT_EQ(sc.rest(t), 1u);
  EXPECT_EQ(t[0].text, "b");  // no '\r'
  ASSERT_TRUE(sc.next());
  EXPECT_EQ(sc.line(), 2);
  EXPECT_EQ(sc.first().text, "VT");
  EXPECT_EQ(sc.first().column, 3);
  ASSERT_EQ(sc.rest(t), 2u);  // the comment is cut
  EXPECT_EQ(t[1].text, "2");
  EXPECT_EQ(t[1].column, 9);
  ASSERT_TRUE(sc.next());
  EXPECT_TRUE(sc.first().text.empty());
  ASSERT_TRUE(sc.next());
  EXPECT_EQ(sc.first().text, "last");
  EXPECT_EQ(sc.line(), 4);
  EXPECT_FALSE(sc.next());
}

TEST(Obj8LineScanner, R0_CommentStartsAnywhereAndBomIsSkipped) {
  LineScanner sc("\xEF\xBB\xBF# only a comment\nANIM_rotate#x\nX a#b c");
  ASSERT_TRUE(sc.next());
  EXPECT_TRUE(sc.first().text.empty());
  ASSERT_TRUE(sc.next());
  EXPECT_EQ(sc.first().text, "ANIM_rotate");
  std::array<Token, 4> t;
  EXPECT_EQ(sc.rest(t), 0u);
  ASSERT_TRUE(sc.next());
  ASSERT_EQ(sc.rest(t), 1u);
  EXPECT_EQ(t[0].text, "a");
}

TEST(Obj8LineScanner, RestStopsWhenFull) {
  LineScanner sc("X 1 2 3 4 5 6");
  ASSERT_TRUE(sc.next());
  std::array<Token, 3> t;
  EXPECT_EQ(sc.rest(t), 3u);
  EXPECT_EQ(t[2].text, "3");
}

}  // namespace
}  // namespace pb::obj8
