#pragma once
// Which local datarefs a share list names, and which names can travel over MQTT at all.
//
// A list entry (share.mqtt.publish / subscribe) is a dataref name, `name` or `name[i]`, or a
// pattern in which `*` stands for any characters within one level (between two `/`):
// `cockpit/*` names cockpit/lamp_test and cockpit/dimmer[2] but not cockpit/overhead/fan. An
// entry without `[i]` also names every element of that array: `cockpit/dimmer` names
// cockpit/dimmer[0], cockpit/dimmer[1], ...
//
// Every name becomes a topic (topics.hpp), so MQTT's own wildcards `+` and `#` cannot be part of
// one, nor can an empty level, a leading `$` (the broker's system topics) or a control character.
#include <optional>
#include <string>
#include <string_view>

namespace pb::mqtt {

// True when `pattern` (a name or a pattern, as above) names `dataref`.
bool matches(std::string_view pattern, std::string_view dataref);

// nullopt when `name` can be shared; else why not, with what to write instead. `pattern`: `*`
// is allowed (a list entry); else the name is concrete (what the daemon hands the link).
std::optional<std::string> check_share_name(std::string_view name, bool pattern);

}  // namespace pb::mqtt
