// core/io/text_format: printf-like number formats and {dataref:format} templates, and what a
// value that is not known shows (dashes, never a number).
#include "io/text_format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace pb {
namespace {

NumberFormat fmt(std::string_view s) {
  std::string why;
  auto f = parse_number_format(s, &why);
  EXPECT_TRUE(f) << s << ": " << why;
  return f.value_or(NumberFormat{});
}

std::string why_not(std::string_view s) {
  std::string why;
  EXPECT_FALSE(parse_number_format(s, &why)) << s;
  return why;
}

TEST(NumberFormat, PrintfConversionsAsPrintfWritesThem) {
  EXPECT_EQ(format_number(fmt("%07.3f"), 118.25), "118.250");
  EXPECT_EQ(format_number(fmt("%07.3f"), 8.33), "008.330");
  EXPECT_EQ(format_number(fmt("%5.0f"), 3500.4), " 3500");
  EXPECT_EQ(format_number(fmt("%-5.1f|"), 2.25), "2.2  |");  // printf rounds half to even here
  EXPECT_EQ(format_number(fmt("%+d"), 7), "+7");
  EXPECT_EQ(format_number(fmt("%04X"), 4660), "1234");
  EXPECT_EQ(format_number(fmt("%o"), 8), "10");
  EXPECT_EQ(format_number(fmt("%g"), 0.5), "0.5");
  EXPECT_EQ(format_number(fmt("%.2e"), 12345.0), "1.23e+04");
}

TEST(NumberFormat, IntegerConversionsRoundTheValue) {
  EXPECT_EQ(format_number(fmt("%d"), 2.5), "3");
  EXPECT_EQ(format_number(fmt("%d"), -2.5), "-3");
  EXPECT_EQ(format_number(fmt("%04d"), 1200.4), "1200");
  EXPECT_EQ(format_number(fmt("%i"), 41.6), "42");
  // A negative number through an unsigned conversion would be a lie: dashes.
  EXPECT_EQ(format_number(fmt("%u"), -1), "----");
  EXPECT_EQ(format_number(fmt("%x"), -1), "----");
}

TEST(NumberFormat, TextAroundTheConversionAndPercentSigns) {
  auto f = fmt("ALT %5.0f ft");
  EXPECT_EQ(f.prefix, "ALT ");
  EXPECT_EQ(f.suffix, " ft");
  EXPECT_EQ(format_number(f, 12000), "ALT 12000 ft");
  EXPECT_EQ(format_number(fmt("%3.0f%%"), 55), " 55%");
  EXPECT_EQ(format_number(fmt("100%% %d"), 1), "100% 1");
}

TEST(NumberFormat, UnknownValuesAreDashesAsWideAsTheField) {
  EXPECT_EQ(format_unknown(fmt("%07.3f")), "---.---");
  EXPECT_EQ(format_unknown(fmt("%5.0f")), "-----");
  EXPECT_EQ(format_unknown(fmt("%d")), "----");
  EXPECT_EQ(format_unknown(fmt("%.1f")), "--.-");
  EXPECT_EQ(format_unknown(fmt("%6.2f")), "---.--");
  EXPECT_EQ(format_unknown(fmt("HDG %03d")), "HDG ----");
  EXPECT_EQ(format_unknown(fmt("%2d")), "----");  // at least four: a dash pair looks like "-1"
}

TEST(NumberFormat, NonFiniteAndHugeValuesAreShownAsUnknown) {
  EXPECT_EQ(format_number(fmt("%07.3f"), std::nan("")), "---.---");
  EXPECT_EQ(format_number(fmt("%d"), std::numeric_limits<double>::infinity()), "----");
  EXPECT_EQ(format_number(fmt("%d"), 1e300), "----");
  EXPECT_EQ(format_number(fmt("%f"), -1e300), "----");
}

TEST(NumberFormat, WhatIsNotAFormatSaysWhatWouldBe) {
  EXPECT_NE(why_not("118.25").find("has no conversion"), std::string::npos);
  EXPECT_NE(why_not("%s").find("not a number conversion"), std::string::npos);
  EXPECT_NE(why_not("%n").find("not a number conversion"), std::string::npos);
  EXPECT_NE(why_not("%ld").find("length modifiers"), std::string::npos);
  EXPECT_NE(why_not("%*d").find("'*' widths"), std::string::npos);
  EXPECT_NE(why_not("%.*f").find("'*' precisions"), std::string::npos);
  EXPECT_NE(why_not("%d %d").find("more than one conversion"), std::string::npos);
  EXPECT_NE(why_not("%1000d").find("larger than 64"), std::string::npos);
  EXPECT_NE(why_not("%5.").find("ends inside"), std::string::npos);
  EXPECT_NE(why_not("%").find("ends inside"), std::string::npos);
}

TEST(TextTemplate, FieldsWithFactorsAndFormats) {
  std::string why;
  auto t = parse_template("COM1 {sim/cockpit2/radios/actuators/com1_frequency_hz_833*0.001:%07.3f} {a/b}", &why);
  ASSERT_TRUE(t) << why;
  ASSERT_EQ(t->fields.size(), 2u);
  EXPECT_EQ(t->fields[0].dataref, "sim/cockpit2/radios/actuators/com1_frequency_hz_833");
  EXPECT_DOUBLE_EQ(t->fields[0].factor, 0.001);
  EXPECT_EQ(t->fields[1].dataref, "a/b");
  EXPECT_EQ(t->fields[1].format.conversion, 'g');
  const std::optional<double> values[] = {118250.0, 3.0};
  EXPECT_EQ(render_template(*t, values), "COM1 118.250 3");
  const std::optional<double> unknown[] = {std::nullopt, 3.0};
  EXPECT_EQ(render_template(*t, unknown), "COM1 ---.--- 3");
}

TEST(TextTemplate, BracesAndLiteralOnlyText) {
  std::string why;
  auto t = parse_template("{{x}} = {a/b:%d}", &why);
  ASSERT_TRUE(t) << why;
  const std::optional<double> v[] = {4.0};
  EXPECT_EQ(render_template(*t, v), "{x} = 4");
  auto plain = parse_template("READY", &why);
  ASSERT_TRUE(plain);
  EXPECT_TRUE(plain->fields.empty());
  EXPECT_EQ(render_template(*plain, {}), "READY");
}

TEST(TextTemplate, MalformedTemplatesNameTheOffsetAndTheProblem) {
  std::string why;
  std::size_t where = 0;
  EXPECT_FALSE(parse_template("ALT {sim/x:%5.0f", &why, &where));
  EXPECT_EQ(where, 4u);
  EXPECT_NE(why.find("without its '}'"), std::string::npos);
  EXPECT_FALSE(parse_template("a } b", &why, &where));
  EXPECT_EQ(where, 2u);
  EXPECT_FALSE(parse_template("{:%d}", &why, &where));
  EXPECT_NE(why.find("names a dataref"), std::string::npos);
  EXPECT_FALSE(parse_template("{sim/x*abc}", &why, &where));
  EXPECT_EQ(where, 6u);
  EXPECT_NE(why.find("factor"), std::string::npos);
  EXPECT_FALSE(parse_template("x {sim/x:%s}", &why, &where));
  EXPECT_EQ(where, 9u);
  EXPECT_NE(why.find("field sim/x"), std::string::npos);
}

}  // namespace
}  // namespace pb
