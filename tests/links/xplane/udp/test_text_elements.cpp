// TextElements: a text dataref over UDP, element by element; whole only when every element
// came since the last outage.
#include "links/xplane/udp/text_elements.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pb::xplane {
namespace {

void feed(TextElements& t, const std::string& bytes) {
  for (std::size_t i = 0; i < bytes.size(); ++i) t.on_element(static_cast<int>(i), static_cast<unsigned char>(bytes[i]));
}

TEST(TextElements, NamesEveryElement) {
  TextElements t(3);
  EXPECT_EQ(t.element_names("sim/aircraft/view/acf_ICAO"),
            (std::vector<std::string>{"sim/aircraft/view/acf_ICAO[0]", "sim/aircraft/view/acf_ICAO[1]",
                                      "sim/aircraft/view/acf_ICAO[2]"}));
}

TEST(TextElements, WholeOnlyWhenEveryElementCame) {
  TextElements t(8);
  feed(t, std::string("KBOS\0\0\0", 7));  // the eighth has not come
  EXPECT_FALSE(t.whole());
  EXPECT_TRUE(t.on_element(7, 0));
  EXPECT_EQ(t.text(), "KBOS");  // up to the first NUL
}

TEST(TextElements, AfterAnOutageEveryElementMustComeAgain) {
  TextElements t(4);
  feed(t, "C172");
  ASSERT_TRUE(t.whole());
  t.reset();
  EXPECT_FALSE(t.whole());
  EXPECT_FALSE(t.on_element(0, 'S'));
  EXPECT_FALSE(t.on_element(1, 'R'));
  EXPECT_FALSE(t.on_element(2, '2'));
  EXPECT_TRUE(t.on_element(3, '2'));
  EXPECT_EQ(t.text(), "SR22");
}

TEST(TextElements, ARepeatedElementDoesNotCountTwice) {
  TextElements t(2);
  t.on_element(0, 'A');
  EXPECT_FALSE(t.on_element(0, 'B'));
  EXPECT_TRUE(t.on_element(1, 0));
  EXPECT_EQ(t.text(), "B");
}

TEST(TextElements, OddValuesAreBytesNotCrashes) {
  TextElements t(3);
  t.on_element(0, 65.4);            // a float that is nearly a byte
  t.on_element(1, -1);              // a signed char's 0xFF
  t.on_element(2, std::nan(""));    // not a number: a NUL
  t.on_element(9, 'X');             // past the end: ignored
  ASSERT_TRUE(t.whole());
  EXPECT_EQ(t.text(), std::string("A\xFF"));
  EXPECT_EQ(t.length(), 3);
}

TEST(TextElements, AFullTextHasNoNul) {
  TextElements t(4);
  feed(t, "N123");
  EXPECT_EQ(t.text(), "N123");
}

}  // namespace
}  // namespace pb::xplane
