#include "links/mqtt/share_pattern.hpp"

#include <algorithm>

#include "links/mqtt/payload.hpp"

namespace pb::mqtt {
namespace {

constexpr auto npos = std::string_view::npos;

// One level, no '/': '*' matches any run of characters. The classic greedy match with one
// backtrack point, which is exact for a single star and for several.
bool level_matches(std::string_view p, std::string_view s) {
  std::size_t pi = 0, si = 0, star = npos, mark = 0;
  while (si < s.size()) {
    if (pi < p.size() && p[pi] == '*') {
      star = pi++;
      mark = si;
    } else if (pi < p.size() && p[pi] == s[si]) {
      ++pi;
      ++si;
    } else if (star != npos) {
      pi = star + 1;
      si = ++mark;
    } else {
      return false;
    }
  }
  while (pi < p.size() && p[pi] == '*') ++pi;
  return pi == p.size();
}

// Level by level, so that a '*' never reaches across a '/'.
bool glob(std::string_view p, std::string_view s) {
  for (;;) {
    const auto pe = p.find('/'), se = s.find('/');
    if ((pe == npos) != (se == npos)) return false;  // a different number of levels
    if (!level_matches(p.substr(0, pe), s.substr(0, se))) return false;
    if (pe == npos) return true;
    p.remove_prefix(pe + 1);
    s.remove_prefix(se + 1);
  }
}

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

}  // namespace

bool matches(std::string_view pattern, std::string_view dataref) {
  if (glob(pattern, dataref)) return true;
  // An entry without [i] names every element of that array.
  const auto open = dataref.rfind('[');
  if (open != npos && !dataref.empty() && dataref.back() == ']' && pattern.find('[') == npos)
    return glob(pattern, dataref.substr(0, open));
  return false;
}

std::optional<std::string> check_share_name(std::string_view name, bool pattern) {
  const std::string q = quoted(name);
  if (name.empty()) return std::string("a dataref name is empty; write e.g. cockpit/lamp_test");
  if (name.size() > kMaxNameBytes)
    return "a dataref name of " + std::to_string(name.size()) + " bytes is longer than the " +
           std::to_string(kMaxNameBytes) + " a topic is given";
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u <= 0x20 || u == 0x7f) return q + " has a space or a control character; a dataref name has none";
  }
  if (!valid_utf8(name)) return q + " is not valid UTF-8";
  if (const auto w = name.find_first_of("+#"); w != npos) {
    std::string fixed(name);
    std::replace_if(
        fixed.begin(), fixed.end(), [](char c) { return c == '+' || c == '#'; }, '*');
    std::string m = q + " holds '" + name[w] + "', an MQTT wildcard: every dataref travels on a topic made of its " +
                    "name, and a topic cannot carry a wildcard; ";
    if (!pattern) return m + "rename the dataref";
    m += "for every dataref of one level write '" + fixed + "' ('*' matches within one level";
    if (name[w] == '#') m += "; list deeper levels as their own entries, e.g. cockpit/*/*";
    return m + ")";
  }
  if (name.front() == '$')
    return q + " starts with '$', which MQTT keeps for the broker's own topics ($SYS); start it with a letter";
  if (name.front() == '/' || name.back() == '/' || name.find("//") != npos)
    return q +
           " has an empty level (a '/' at either end, or '//'); write its levels between single slashes, e.g. "
           "cockpit/lamp_test";
  if (!pattern && name.find('*') != npos)
    return q + ": '*' belongs in a share list's patterns, not in a dataref's name";
  const auto open = name.find('[');
  const auto close = name.find(']');
  if (open == npos) {
    if (close != npos) return q + ": ']' without '['; an array element is written name[i], e.g. cockpit/dimmer[2]";
    return std::nullopt;
  }
  if (name.back() != ']' || close != name.size() - 1 || name.find('[', open + 1) != npos)
    return q + ": an array element is written name[i] with the index last, e.g. cockpit/dimmer[2]";
  if (open == 0 || name[open - 1] == '/') return q + ": an index belongs to a name, e.g. cockpit/dimmer[2]";
  const std::string_view index = name.substr(open + 1, name.size() - open - 2);
  if (pattern && index == "*") return std::nullopt;
  if (index.empty() || index.size() > 9 ||
      !std::all_of(index.begin(), index.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return q + ": an array index is a whole number from 0 to 999999999, e.g. cockpit/dimmer[2]" +
           (pattern ? std::string(" (or [*] for every element)") : std::string());
  if (index.size() > 1 && index[0] == '0') {
    const auto digits = index.find_first_not_of('0');
    return q + ": write the index without leading zeros: " + std::string(name.substr(0, open)) + "[" +
           std::string(digits == npos ? std::string_view("0") : index.substr(digits)) + "]";
  }
  return std::nullopt;
}

}  // namespace pb::mqtt
