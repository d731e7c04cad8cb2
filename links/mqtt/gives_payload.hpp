#pragma once
// PREFIX/$panel/P/gives: the JSON array of the dataref names panel P publishes, retained. It lets
// a subscriber know who publishes what it takes (so it can follow that panel's status), and it
// lets two panels that publish one dataref be named together.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pb::mqtt {

// A cockpit's worth of names (thousands) fits many times over.
inline constexpr std::size_t kMaxGivesPayload = 1 << 20;

// ["cockpit/lamp_test","cockpit/dimmer[2]"]
std::string gives_payload(const std::vector<std::string>& names);

// The names, or nullopt (with *why) unless the payload is a JSON array of strings each of which
// is a concrete dataref name (share_pattern.hpp). An empty payload (the retained copy deleted)
// is an empty list. Never throws.
std::optional<std::vector<std::string>> parse_gives_payload(std::string_view payload, std::string* why = nullptr);

}  // namespace pb::mqtt
