#include "links/mqtt/topics.hpp"

#include <algorithm>

#include "links/mqtt/share_pattern.hpp"

namespace pb::mqtt {
namespace {

constexpr auto npos = std::string_view::npos;
constexpr std::string_view kPanelLevel = "$panel/";

bool fail(std::string* why, std::string text) {
  if (why) *why = std::move(text);
  return false;
}

bool prefix_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' ||
         c == '.' || c == '/';
}

std::string_view suffix(PanelTopic which) { return which == PanelTopic::status ? "/status" : "/gives"; }

}  // namespace

std::optional<std::string> check_prefix(std::string_view prefix) {
  const std::string q = "'" + std::string(prefix) + "'";
  if (prefix.empty()) return std::string("the topic prefix is empty; write e.g. panelbridge");
  if (prefix.size() > 256) return std::string("the topic prefix is longer than 256 characters");
  if (!std::all_of(prefix.begin(), prefix.end(), prefix_char))
    return q +
           " has a character a topic prefix does not take: write its levels with letters, digits, '-', '_' and "
           "'.', between single slashes (e.g. panelbridge or home/cockpit)";
  if (prefix.front() == '/' || prefix.back() == '/' || prefix.find("//") != npos)
    return q + " has an empty level (a '/' at either end, or '//'); write e.g. home/cockpit";
  return std::nullopt;
}

std::optional<std::string> check_panel_name(std::string_view panel) {
  const bool ok = !panel.empty() && panel.size() <= 64 && std::all_of(panel.begin(), panel.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
  });
  if (ok) return std::nullopt;
  return "'" + std::string(panel) + "' is not a panel name: 1 to 64 letters, digits, '-' and '_'";
}

std::string dataref_topic(std::string_view prefix, std::string_view dataref) {
  std::string t;
  t.reserve(prefix.size() + dataref.size() + 2);
  t.append(prefix).push_back('/');
  const auto open = dataref.find('[');
  if (open == npos) {
    t.append(dataref);
  } else {
    t.append(dataref.substr(0, open)).push_back('/');
    t.append(dataref.substr(open));
  }
  return t;
}

std::string panel_topic(std::string_view prefix, std::string_view panel, PanelTopic which) {
  std::string t(prefix);
  t.push_back('/');
  t.append(kPanelLevel).append(panel).append(suffix(which));
  return t;
}

std::string every_panel_topic(std::string_view prefix, PanelTopic which) { return panel_topic(prefix, "+", which); }

std::optional<ParsedTopic> parse_topic(std::string_view prefix, std::string_view topic, std::string* why) {
  if (topic.size() <= prefix.size() + 1 || topic.substr(0, prefix.size()) != prefix || topic[prefix.size()] != '/') {
    fail(why, "not under the prefix '" + std::string(prefix) + "/'");
    return std::nullopt;
  }
  const std::string_view rest = topic.substr(prefix.size() + 1);
  if (rest.substr(0, kPanelLevel.size()) == kPanelLevel) {
    const std::string_view tail = rest.substr(kPanelLevel.size());
    const auto slash = tail.find('/');
    if (slash == npos) {
      fail(why, "a $panel topic is $panel/NAME/status or $panel/NAME/gives");
      return std::nullopt;
    }
    const std::string_view panel = tail.substr(0, slash);
    const std::string_view what = tail.substr(slash);
    ParsedTopic out{
        what == suffix(PanelTopic::status) ? ParsedTopic::Kind::panel_status : ParsedTopic::Kind::panel_gives,
        std::string(panel)};
    if (what != suffix(PanelTopic::status) && what != suffix(PanelTopic::gives)) {
      fail(why, "a $panel topic is $panel/NAME/status or $panel/NAME/gives");
      return std::nullopt;
    }
    if (auto bad = check_panel_name(panel)) {
      fail(why, *bad);
      return std::nullopt;
    }
    return out;
  }
  // The index level: the last one, if it is [digits].
  std::string name;
  const auto last_slash = rest.rfind('/');
  const std::string_view last = last_slash == npos ? rest : rest.substr(last_slash + 1);
  if (last_slash != npos && last.size() >= 3 && last.front() == '[' && last.back() == ']') {
    name.assign(rest.substr(0, last_slash)).append(last);
  } else {
    name.assign(rest);
  }
  if (auto bad = check_share_name(name, false)) {
    fail(why, *bad);
    return std::nullopt;
  }
  // One to one: "a/b[2]" written as a level of its own, "a/[02]" and the like are not a name's topic.
  if (dataref_topic(prefix, name) != topic) {
    fail(why, "not the topic of a dataref (an index is a level of its own, written [i], e.g. " + std::string(prefix) +
                  "/cockpit/dimmer/[2])");
    return std::nullopt;
  }
  return ParsedTopic{ParsedTopic::Kind::dataref, std::move(name)};
}

}  // namespace pb::mqtt
