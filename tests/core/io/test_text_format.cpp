// core/io/text_format: printf-like number formats, %s for text (byte) datarefs, and
// {dataref:format} templates, and what a value that is not known shows (dashes, never a number).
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
  // Each refused format, and what its reason names.
  const std::pair<const char*, const char*> refused[] = {
      {"118.25", "has no conversion"},
      {"%n", "conversion '%n' is not supported"},
      {"%c", "or s (a text dataref)"},
      {"%ls", "length modifiers"},
      {"%*s", "'*' widths"},
      {"%ld", "length modifiers"},
      {"%*d", "'*' widths"},
      {"%.*f", "'*' precisions"},
      {"%d %d", "more than one conversion"},
      {"%1000d", "larger than 64"},
      {"%5.", "ends inside"},
      {"%", "ends inside"},
  };
  for (const auto& [format, reason] : refused) EXPECT_NE(why_not(format).find(reason), std::string::npos) << format;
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
  EXPECT_EQ(render_template(*plain, std::span<const std::optional<double>>{}), "READY");
  EXPECT_EQ(render_template(*plain, std::span<const FieldValue>{}), "READY");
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
  EXPECT_FALSE(parse_template("x {sim/x:%+s}", &why, &where));
  EXPECT_EQ(where, 9u);
  EXPECT_NE(why.find("field sim/x: %s does not take the flag '+'"), std::string::npos) << why;
  EXPECT_FALSE(parse_template("x {sim/x*2:%s}", &why, &where));
  EXPECT_EQ(where, 8u);
  EXPECT_NE(why.find("a factor scales a number"), std::string::npos) << why;
}

TEST(TextFormat, PercentSIsATextWithWidthPrecisionAndLeftJustify) {
  const auto s = fmt("%s");
  EXPECT_TRUE(s.text());
  EXPECT_FALSE(s.integer());
  EXPECT_FALSE(fmt("%d").text());
  EXPECT_EQ(format_text(s, "KBOS"), "KBOS");
  EXPECT_EQ(format_text(fmt("%-6s|"), "BOS"), "BOS   |");
  EXPECT_EQ(format_text(fmt("%6s|"), "BOS"), "   BOS|");
  EXPECT_EQ(format_text(fmt("%.3s"), "KBOS"), "KBO");
  EXPECT_EQ(format_text(fmt("%.3s"), "KB"), "KB");
  EXPECT_EQ(format_text(fmt("%8.2s"), "KBOS"), "      KB");
  EXPECT_EQ(format_text(fmt("%-8.2s|"), "KBOS"), "KB      |");
  EXPECT_EQ(format_text(fmt("%2s"), "KBOS"), "KBOS");  // a width is a minimum, as in printf
  const auto nav = fmt("NAV %s");
  EXPECT_EQ(nav.prefix, "NAV ");
  EXPECT_EQ(format_text(nav, "IBOS"), "NAV IBOS");
  EXPECT_EQ(format_text(fmt("[%s] 100%%"), "X"), "[X] 100%");
}

TEST(TextFormat, TheBytesUpToTheFirstNulAndNonPrintableBytesAsQuestionMarks) {
  using namespace std::string_view_literals;
  EXPECT_EQ(format_text(fmt("%s|"), "KBOS\0\0\0"sv), "KBOS|");
  EXPECT_EQ(format_text(fmt("%-6s|"), "KBOS\0\0\0"sv), "KBOS  |");
  EXPECT_EQ(format_text(fmt("%s"), "AB\0CD"sv), "AB");
  EXPECT_EQ(format_text(fmt("%s"), "A\tB\nC\x7f\x80\xff~ "sv), "A?B?C???~ ");
  EXPECT_EQ(format_text(fmt("%s"), "\xc3\xa9t\xc3\xa9"sv), "??t??");  // UTF-8: one '?' per byte
  EXPECT_EQ(format_text(fmt("%.2s"), "\x01\x02\x03"sv), "??");
}

TEST(TextFormat, AnEmptyTextIsBlanks) {
  using namespace std::string_view_literals;
  EXPECT_EQ(format_text(fmt("%s"), ""), "");
  EXPECT_EQ(format_text(fmt("[%s]"), "\0\0\0"sv), "[]");
  EXPECT_EQ(format_text(fmt("%4s|"), ""), "    |");
  EXPECT_EQ(format_text(fmt("NAV %-4s"), ""), "NAV     ");
}

TEST(TextFormat, UnknownTextIsDashesAsWideAsTheWidthElseThePrecisionElseFour) {
  EXPECT_EQ(format_unknown(fmt("%s")), "----");
  EXPECT_EQ(format_unknown(fmt("%6s")), "------");
  EXPECT_EQ(format_unknown(fmt("%-2s|")), "--|");  // no minimum of four: the width is the field
  EXPECT_EQ(format_unknown(fmt("%.3s")), "---");
  EXPECT_EQ(format_unknown(fmt("%8.2s")), "--------");
  EXPECT_EQ(format_unknown(fmt("NAV %s!")), "NAV ----!");
}

TEST(TextFormat, ANumberIsNotATextAndATextIsNotANumber) {
  EXPECT_EQ(format_number(fmt("%s"), 42.0), "----");
  EXPECT_EQ(format_number(fmt("ID %5s"), 1.0), "ID -----");
  EXPECT_EQ(format_text(fmt("%07.3f"), "118.250"), "---.---");
  EXPECT_EQ(format_text(fmt("%d"), "7"), "----");
}

TEST(TextFormat, PercentSTakesOnlyTheMinusFlag) {
  for (const char* spec : {"%+s", "%05s", "% s", "%#s", "%-+s"}) {
    const auto why = why_not(spec);
    EXPECT_NE(why.find("%s does not take the flag"), std::string::npos) << spec << ": " << why;
    EXPECT_NE(why.find("a text takes '-' (left-justify), a width and a precision"), std::string::npos) << why;
  }
  EXPECT_EQ(why_not("%+s"),
            "%s does not take the flag '+': a text takes '-' (left-justify), a width and a precision (the most bytes "
            "shown), e.g. %-8s or %.3s");
  EXPECT_NE(why_not("%05s").find("flag '0'"), std::string::npos);
  EXPECT_NE(why_not("%s %s").find("more than one conversion"), std::string::npos);
  EXPECT_NE(why_not("%.100s").find("larger than 64"), std::string::npos);
  EXPECT_EQ(fmt("%--4s").flags, "-");
}

TEST(TextTemplate, TextFieldsAndNumberFieldsTogether) {
  std::string why;
  auto t = parse_template("{sim/cockpit2/radios/indicators/nav1_nav_id:%-4s} {sim/nav1_hz*0.01:%6.2f}\n{sim/icao:%s}",
                          &why);
  ASSERT_TRUE(t) << why;
  ASSERT_EQ(t->fields.size(), 3u);
  EXPECT_TRUE(t->fields[0].format.text());
  EXPECT_FALSE(t->fields[1].format.text());
  using namespace std::string_literals;
  const FieldValue values[] = {"IBOS\0\0\0\0"s, 11030.0, "B738"s};
  EXPECT_EQ(render_template(*t, values), "IBOS 110.30\nB738");
  const FieldValue unknown[] = {std::monostate{}, std::monostate{}, "KBOS"s};
  EXPECT_EQ(render_template(*t, unknown), "---- ---.--\nKBOS");
  // Fewer values than fields: the rest are not known.
  const FieldValue one[] = {"BOS"s};
  EXPECT_EQ(render_template(*t, one), "BOS  ---.--\n----");
  // The number-only overload gives a text field no text: dashes.
  const std::optional<double> numbers[] = {1.0, 11030.0, std::nullopt};
  EXPECT_EQ(render_template(*t, numbers), "---- 110.30\n----");
}

TEST(TextTemplate, AMismatchShowsDashes) {
  std::string why;
  auto t = parse_template("{sim/hdg:%03d} {sim/id:%s}", &why);
  ASSERT_TRUE(t) << why;
  using namespace std::string_literals;
  const FieldValue swapped[] = {"270"s, 270.0};  // a text to a number field, a number to a text field
  EXPECT_EQ(render_template(*t, swapped), "---- ----");
  const FieldValue right[] = {270.0, "KBOS"s};
  EXPECT_EQ(render_template(*t, right), "270 KBOS");
  const FieldValue nan[] = {std::nan(""), ""s};
  EXPECT_EQ(render_template(*t, nan), "---- ");
}

TEST(TextTemplate, AFactorOnATextFieldIsRefused) {
  std::string why;
  std::size_t where = 0;
  EXPECT_FALSE(parse_template("ID {sim/x*2:%s}", &why, &where));
  EXPECT_EQ(where, 9u);
  EXPECT_EQ(why, "field sim/x: a factor scales a number; a text (%s) is shown as it is: write {sim/x:%s}");
  EXPECT_FALSE(parse_template("{sim/x:%+s}", &why, &where));
  EXPECT_EQ(where, 7u);
  EXPECT_NE(why.find("field sim/x: %s does not take the flag '+'"), std::string::npos);
  EXPECT_TRUE(parse_template("{sim/x*2:%d} {sim/y:%s}", &why)) << why;
}

}  // namespace
}  // namespace pb
