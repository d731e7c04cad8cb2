#pragma once
// Where each message goes: one topic per dataref, and two per panel.
//
//   PREFIX/NAME              a dataref's value; an array element's index is a level of its own,
//                            written [i]: cockpit/dimmer[2] <-> panelbridge/cockpit/dimmer/[2]
//                            (so `panelbridge/cockpit/dimmer/#` is the whole array to a tool)
//   PREFIX/$panel/P/status   "online" (retained) while panel P's daemon is connected; its Last
//                            Will, and a clean stop, set "offline"
//   PREFIX/$panel/P/gives    the JSON array of the dataref names P publishes (gives_payload.hpp)
//
// Dataref names never start with '$' (share_pattern.hpp), so no dataref's topic is a panel's.
// Every function is pure; a topic is refused unless it is exactly what the functions here
// would have written for the name it parses to (the mapping is one to one).
#include <optional>
#include <string>
#include <string_view>

namespace pb::mqtt {

// nullopt if `prefix` can start every topic (levels of letters, digits and - _ . only, no
// wildcard, no empty level, no leading '$'); else why not and what to write.
std::optional<std::string> check_prefix(std::string_view prefix);
// nullopt if `panel` is a panel name (letters, digits, - and _; 1 to 64 of them).
std::optional<std::string> check_panel_name(std::string_view panel);

// The topic of a dataref (a name check_share_name() accepts as concrete).
std::string dataref_topic(std::string_view prefix, std::string_view dataref);

enum class PanelTopic { status, gives };
std::string panel_topic(std::string_view prefix, std::string_view panel, PanelTopic which);
// The subscriptions that hear every panel's status, or every panel's gives.
std::string every_panel_topic(std::string_view prefix, PanelTopic which);

struct ParsedTopic {
  enum class Kind { dataref, panel_status, panel_gives } kind = Kind::dataref;
  std::string name;  // the dataref's name, or the panel's
  bool operator==(const ParsedTopic&) const = default;
};
// What a received topic is; nullopt (with *why) if it is none of the above under `prefix`.
std::optional<ParsedTopic> parse_topic(std::string_view prefix, std::string_view topic, std::string* why = nullptr);

}  // namespace pb::mqtt
