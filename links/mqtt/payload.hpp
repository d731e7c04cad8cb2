#pragma once
// What travels in a message: the value of one dataref, as text.
//
// A number is written the shortest way that reads back exactly ("0.5", "1", "-3.25", never
// "0.500000"), which is also what a person types into mosquitto_pub, Node-RED or Home Assistant.
// It is read back strictly: the whole payload is one finite number, nothing before or after it
// ("nan", "1e999", "", "abc", "1.5x", " 1" and "1\n" are refused). A text dataref's payload is
// the text itself (valid UTF-8). An EMPTY payload is not a value at all: it says the value is
// gone (the publisher withdrew it), and as a retained message it deletes the broker's copy.
//
// Payloads above the limits are refused whole: a value never needs more, and a flood of big
// messages should cost the loop nothing but a length check.
//
// Pure: no I/O, no allocation beyond the returned strings.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace pb::mqtt {

inline constexpr std::size_t kMaxNumberPayload = 256;
inline constexpr std::size_t kMaxTextPayload = 1024;
// A dataref name (and so a topic's tail) longer than this is refused where it is checked.
inline constexpr std::size_t kMaxNameBytes = 1024;

enum class Refusal : std::uint8_t { none, oversized, malformed };
const char* to_string(Refusal r);

// The shortest text that reads back as exactly `v`. `v` must be finite.
std::string number_payload(double v);

// Refusal::none with *out set, or why the payload is not a number.
Refusal parse_number_payload(std::string_view payload, double* out);

// Refusal::none if `payload` is a text value: at most kMaxTextPayload bytes of valid UTF-8.
Refusal check_text_payload(std::string_view payload);

// A panel's status topic: "online" (retained once connected) or "offline" (the Last Will, or
// written by a clean stop). nullopt for anything else, which is refused.
std::optional<bool> parse_status_payload(std::string_view payload);
inline constexpr std::string_view kOnline = "online";
inline constexpr std::string_view kOffline = "offline";

// RFC 3629 UTF-8: no overlong forms, no surrogates, nothing above U+10FFFF. (MQTT requires it of
// topics; brokers drop a client that sends a topic that is not.)
bool valid_utf8(std::string_view s);

}  // namespace pb::mqtt
