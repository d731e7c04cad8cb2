#pragma once
// Numbers and datarefs as text, for displays (7-segment modules, character LCDs).
//
// NumberFormat: one printf conversion with the text around it, e.g. "%07.3f", "ALT %5.0f ft",
// "%+d", "%04X", "NAV %-4s". Flags - + space 0 #, a width, a precision, and one of
// d i u x X o f F e E g G (integer conversions round the value), or s: a text dataref (X-Plane's
// byte[N], a C string) shown as text, which takes only the flag '-' (left-justify), a width and
// a precision (the most bytes shown). "%%" is a literal percent sign. Exactly one conversion;
// `*` widths, length modifiers and %c/%n are rejected (a panel file cannot make printf read
// memory it was not given; a text is formatted by hand, never by printf).
//
// TextTemplate: literal text with `{DATAREF:FORMAT}` fields, e.g.
//   "COM1 {sim/cockpit2/radios/actuators/com1_frequency_hz_833*0.001:%07.3f}"
// A field is a dataref name, an optional `*FACTOR` (applied before formatting: kHz -> MHz),
// and an optional `:FORMAT` (a NumberFormat; default "%g"). `{NAME:%s}` is a text field (no
// factor: a text is shown as it is). "{{" and "}}" are literal braces.
//
// A value that is not known (never measured, or stale) is never formatted: its field shows
// dashes, as wide as the field would be ("%07.3f" -> "---.---", "%5.0f" -> "-----", "%d" ->
// "----"), so a display never shows a number nobody measured. NaN and infinities are shown the
// same way; a text's unknown field is dashes as wide as its width (else its precision, else
// "----"), and a number given to %s (or a text to a number conversion) shows dashes too. A
// text shows its bytes up to the first NUL, a byte outside printable ASCII as '?'. Pure: no
// I/O, no locale (the decimal point is always '.').
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace pb {

struct NumberFormat {
  std::string prefix, suffix;  // literal text around the conversion ("%%" already undone)
  std::string flags;           // any of "-+ 0#", in the order given
  int width = 0;               // 0 = none
  int precision = -1;          // -1 = none
  char conversion = 'g';

  bool integer() const;  // d i u x X o: the value is rounded first
  bool text() const { return conversion == 's'; }  // a text dataref (byte[N])
};

// nullopt and *why (what is wrong, and what would be valid) when `spec` is not a format.
std::optional<NumberFormat> parse_number_format(std::string_view spec, std::string* why);
// The value formatted (dashes when it is not finite, or does not fit an integer conversion;
// dashes for a text format: a number is not a text).
std::string format_number(const NumberFormat& f, double value);
// A text through a %s format: its bytes up to the first NUL, a byte outside 0x20..0x7E as '?',
// at most `precision` of them, padded with spaces to the width (on the left unless '-'), with
// prefix and suffix. For a number format: dashes (format_unknown).
std::string format_text(const NumberFormat& f, std::string_view text);
// What the format shows for a value that is not known: the field as dashes (prefix and
// suffix kept).
std::string format_unknown(const NumberFormat& f);

struct TemplateField {
  std::string dataref;
  double factor = 1.0;
  NumberFormat format;
};

struct TextTemplate {
  // Literal text and fields, in order; part i is literal text when field is empty.
  struct Part {
    std::string text;
    std::optional<std::size_t> field;  // index into fields
  };
  std::vector<Part> parts;
  std::vector<TemplateField> fields;
};

// nullopt, *why and *where (the offset into `text` of the problem) when malformed.
std::optional<TextTemplate> parse_template(std::string_view text, std::string* why, std::size_t* where = nullptr);
// One value per field (nullopt: not known -> dashes).
std::string render_template(const TextTemplate& t, std::span<const std::optional<double>> values);
// A field's value: not known (monostate), a number or a text.
using FieldValue = std::variant<std::monostate, double, std::string>;
// One value per field: a text field (%s) given a text shows format_text, a number field given
// a number format_number (times its factor); not known, missing, or a number given to a text
// field (or a text to a number field) shows dashes (format_unknown).
std::string render_template(const TextTemplate& t, std::span<const FieldValue> values);

}  // namespace pb
