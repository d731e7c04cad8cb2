#include "io/text_format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>


namespace pb {

namespace {

constexpr std::string_view kConversions = "diuxXofFeEgGs";
constexpr std::string_view kFlags = "-+ 0#";
constexpr int kMaxWidth = 64;  // more than any display has characters

// "%%" -> "%"; false if a lone '%' remains.
bool unescape_percent(std::string_view in, std::string& out) {
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (in[i] != '%') {
      out += in[i];
      continue;
    }
    if (i + 1 < in.size() && in[i + 1] == '%') {
      out += '%';
      ++i;
      continue;
    }
    return false;
  }
  return true;
}

bool read_int(std::string_view s, std::size_t& i, int& v) {
  const std::size_t start = i;
  v = 0;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
    v = v * 10 + (s[i] - '0');
    if (v > kMaxWidth) return false;
    ++i;
  }
  return i > start;
}

}  // namespace

bool NumberFormat::integer() const { return std::string_view("diuxXo").find(conversion) != std::string_view::npos; }

std::optional<NumberFormat> parse_number_format(std::string_view spec, std::string* why) {
  auto fail = [&](const std::string& w) -> std::optional<NumberFormat> {
    if (why) *why = w;
    return std::nullopt;
  };
  const std::string valid = "a printf format with one conversion such as %07.3f, %5.0f, %d, %04X or %s";
  // The conversion: the first '%' not followed by another '%'.
  std::size_t at = std::string_view::npos;
  for (std::size_t i = 0; i < spec.size(); ++i) {
    if (spec[i] != '%') continue;
    if (i + 1 < spec.size() && spec[i + 1] == '%') {
      ++i;
      continue;
    }
    at = i;
    break;
  }
  if (at == std::string_view::npos) return fail("'" + std::string(spec) + "' has no conversion; expected " + valid);
  NumberFormat f;
  if (!unescape_percent(spec.substr(0, at), f.prefix)) return fail("unexpected '%' in '" + std::string(spec) + "'");
  std::size_t i = at + 1;
  while (i < spec.size() && kFlags.find(spec[i]) != std::string_view::npos) {
    if (f.flags.find(spec[i]) == std::string::npos) f.flags += spec[i];
    ++i;
  }
  if (i < spec.size() && spec[i] == '*') return fail("'*' widths are not supported; write the width as a number");
  if (i < spec.size() && spec[i] >= '0' && spec[i] <= '9' && !read_int(spec, i, f.width))
    return fail("width in '" + std::string(spec) + "' is larger than " + std::to_string(kMaxWidth));
  if (i < spec.size() && spec[i] == '.') {
    ++i;
    if (i < spec.size() && spec[i] == '*') return fail("'*' precisions are not supported; write the precision as a number");
    if (!read_int(spec, i, f.precision)) {
      if (i < spec.size() && spec[i] >= '0' && spec[i] <= '9')
        return fail("precision in '" + std::string(spec) + "' is larger than " + std::to_string(kMaxWidth));
      f.precision = 0;  // "%.f" is precision 0, as in printf
    }
  }
  if (i >= spec.size()) return fail("'" + std::string(spec) + "' ends inside its conversion; expected " + valid);
  const char c = spec[i];
  if (std::string_view("hlLqjzt").find(c) != std::string_view::npos)
    return fail("length modifiers ('" + std::string(1, c) +
                "') are not needed: a value is a number, or a text (%s); expected " + valid);
  if (kConversions.find(c) == std::string_view::npos)
    return fail("conversion '%" + std::string(1, c) +
                "' is not supported; expected one of d i u x X o f F e E g G (a number) or s (a text dataref)");
  f.conversion = c;
  if (f.text())
    for (const char flag : f.flags)
      if (flag != '-')
        return fail("%s does not take the flag '" + std::string(1, flag) +
                    "': a text takes '-' (left-justify), a width and a precision (the most bytes shown), e.g. %-8s "
                    "or %.3s");
  if (!unescape_percent(spec.substr(i + 1), f.suffix))
    return fail("'" + std::string(spec) + "' has more than one conversion; a format shows one value");
  return f;
}

namespace {

std::string printf_spec(const NumberFormat& f, bool as_integer) {
  std::string s = "%" + f.flags;
  if (f.width > 0) s += std::to_string(f.width);
  if (f.precision >= 0) s += "." + std::to_string(f.precision);
  if (as_integer) s += "ll";  // the value is passed as a (unsigned) long long
  s += f.conversion == 'i' ? 'd' : f.conversion;
  return s;
}

}  // namespace

std::string format_number(const NumberFormat& f, double value) {
  if (f.text() || !std::isfinite(value)) return format_unknown(f);
  char buf[160];
  int n = 0;
  if (f.integer()) {
    const double r = std::round(value);
    // Out of the range of a 64-bit integer: nothing sensible to show.
    if (r < -9.2e18 || r > 9.2e18) return format_unknown(f);
    const long long v = static_cast<long long>(r);
    const std::string spec = printf_spec(f, true);
    if (f.conversion == 'u' || f.conversion == 'x' || f.conversion == 'X' || f.conversion == 'o') {
      if (v < 0) return format_unknown(f);  // an unsigned conversion of a negative number lies
      n = std::snprintf(buf, sizeof buf, spec.c_str(), static_cast<unsigned long long>(v));
    } else {
      n = std::snprintf(buf, sizeof buf, spec.c_str(), v);
    }
  } else {
    // %f of 1e300 is 300 digits: such a value fits no display; show it as unknown.
    if (std::fabs(value) >= 1e30 && (f.conversion == 'f' || f.conversion == 'F')) return format_unknown(f);
    const std::string spec = printf_spec(f, false);
    n = std::snprintf(buf, sizeof buf, spec.c_str(), value);
  }
  if (n < 0 || n >= static_cast<int>(sizeof buf)) return format_unknown(f);
  return f.prefix + std::string(buf, static_cast<std::size_t>(n)) + f.suffix;
}

std::string format_text(const NumberFormat& f, std::string_view text) {
  if (!f.text()) return format_unknown(f);
  // By hand, not snprintf: the bytes are the sim's, and a C string may have no NUL.
  std::string field;
  for (const char c : text) {
    if (c == '\0') break;
    if (f.precision >= 0 && field.size() >= static_cast<std::size_t>(f.precision)) break;
    field += (c >= 0x20 && c <= 0x7E) ? c : '?';
  }
  const std::size_t width = static_cast<std::size_t>(f.width);
  if (field.size() < width) {
    const std::string pad(width - field.size(), ' ');
    field = f.flags.find('-') != std::string::npos ? field + pad : pad + field;
  }
  return f.prefix + field + f.suffix;
}

std::string format_unknown(const NumberFormat& f) {
  if (f.text()) {
    const int dashes = f.width > 0 ? f.width : f.precision >= 0 ? f.precision : 4;
    return f.prefix + std::string(static_cast<std::size_t>(dashes), '-') + f.suffix;
  }
  const bool fraction = !f.integer() && f.precision > 0 && (f.conversion == 'f' || f.conversion == 'F');
  const int total = std::max(f.width, 4);
  std::string field;
  if (fraction) {
    const int whole = std::max(1, total - f.precision - 1);
    field = std::string(static_cast<std::size_t>(whole), '-') + "." + std::string(static_cast<std::size_t>(f.precision), '-');
  } else {
    field = std::string(static_cast<std::size_t>(total), '-');
  }
  return f.prefix + field + f.suffix;
}

std::optional<TextTemplate> parse_template(std::string_view text, std::string* why, std::size_t* where) {
  auto fail = [&](std::size_t at, const std::string& w) -> std::optional<TextTemplate> {
    if (why) *why = w;
    if (where) *where = at;
    return std::nullopt;
  };
  TextTemplate t;
  std::string literal;
  auto flush = [&] {
    if (!literal.empty()) t.parts.push_back({std::move(literal), std::nullopt});
    literal.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '}') {
      if (i + 1 < text.size() && text[i + 1] == '}') {
        literal += '}';
        ++i;
        continue;
      }
      return fail(i, "a lone '}' (write '}}' for a brace)");
    }
    if (c != '{') {
      literal += c;
      continue;
    }
    if (i + 1 < text.size() && text[i + 1] == '{') {
      literal += '{';
      ++i;
      continue;
    }
    const auto close = text.find('}', i + 1);
    if (close == std::string_view::npos) return fail(i, "'{' without its '}' (a field is {DATAREF:FORMAT}; '{{' is a brace)");
    std::string_view body = text.substr(i + 1, close - i - 1);
    TemplateField field;
    std::string_view fmt = "%g";
    std::optional<std::size_t> star_at;  // where a factor is
    if (auto colon = body.find(':'); colon != std::string_view::npos) {
      fmt = body.substr(colon + 1);
      body = body.substr(0, colon);
    }
    if (auto star = body.find('*'); star != std::string_view::npos) {
      std::string_view factor = body.substr(star + 1);
      while (!factor.empty() && factor.front() == ' ') factor.remove_prefix(1);
      while (!factor.empty() && factor.back() == ' ') factor.remove_suffix(1);
      double v = 0;
      auto [end, ec] = std::from_chars(factor.data(), factor.data() + factor.size(), v);
      if (factor.empty() || ec != std::errc() || end != factor.data() + factor.size() || !std::isfinite(v))
        return fail(i + 1 + star, "the factor after '*' must be a number, e.g. {sim/x*0.001:%07.3f}");
      field.factor = v;
      star_at = i + 1 + star;
      body = body.substr(0, star);
    }
    while (!body.empty() && body.front() == ' ') body.remove_prefix(1);
    while (!body.empty() && body.back() == ' ') body.remove_suffix(1);
    if (body.empty()) return fail(i + 1, "a field names a dataref: {DATAREF} or {DATAREF:FORMAT}");
    field.dataref = std::string(body);
    std::string fwhy;
    auto f = parse_number_format(fmt, &fwhy);
    if (!f) return fail(i + 1 + (fmt.data() - (text.data() + i + 1)), "field " + field.dataref + ": " + fwhy);
    if (f->text() && star_at)
      return fail(*star_at, "field " + field.dataref +
                                ": a factor scales a number; a text (%s) is shown as it is: write {" + field.dataref +
                                ":" + std::string(fmt) + "}");
    field.format = std::move(*f);
    flush();
    t.parts.push_back({"", t.fields.size()});
    t.fields.push_back(std::move(field));
    i = close;
  }
  flush();
  return t;
}

std::string render_template(const TextTemplate& t, std::span<const std::optional<double>> values) {
  std::vector<FieldValue> v(values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    if (values[i]) v[i] = *values[i];
  return render_template(t, std::span<const FieldValue>(v));
}

std::string render_template(const TextTemplate& t, std::span<const FieldValue> values) {
  std::string out;
  for (const auto& p : t.parts) {
    if (!p.field) {
      out += p.text;
      continue;
    }
    const auto& f = t.fields[*p.field];
    const FieldValue* v = *p.field < values.size() ? &values[*p.field] : nullptr;
    if (const auto* text = v ? std::get_if<std::string>(v) : nullptr; text && f.format.text())
      out += format_text(f.format, *text);
    else if (const auto* number = v ? std::get_if<double>(v) : nullptr; number && !f.format.text())
      out += format_number(f.format, *number * f.factor);
    else
      out += format_unknown(f.format);  // not known, or a number for a text (a text for a number)
  }
  return out;
}

}  // namespace pb
