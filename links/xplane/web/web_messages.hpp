#pragma once
// X-Plane's local Web API, the words on the wire (../shared/xplane-webapi: REST and WebSocket
// JSON), built and read here so the link itself only moves them. Pure: no I/O. Every parse
// returns nullopt (with *why) for what does not match the specification, never throws.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace pb::xplane::web {

// GET /api/capabilities: the API versions offered ("v1", "v2", ...) as numbers, ascending, and
// X-Plane's version. (X-Plane 12.1.1-12.1.3 has no such endpoint: it answers 404, which means
// v1 only.)
struct Capabilities {
  std::vector<int> versions;
  std::string xplane_version;
  int best() const { return versions.empty() ? 1 : versions.back(); }
};
std::optional<Capabilities> parse_capabilities(std::string_view body, std::string* why = nullptr);

// GET /api/vN/datarefs?filter[name]=A&filter[name]=B (or commands): each name found, its id
// and value type (commands have none).
struct Found {
  std::string name;
  std::int64_t id = 0;
  std::string value_type;  // float, double, int, int_array, float_array, data ("" for a command)
};
std::optional<std::vector<Found>> parse_lookup(std::string_view body, std::string* why = nullptr);
// The query of a look-up (names percent-encoded): "filter%5Bname%5D=sim%2Fa&filter%5Bname%5D=...".
std::string lookup_query(const std::vector<std::string>& names);

// An error body ({"error_code": "...", "error_message": "..."}), as far as it is one.
struct ErrorBody {
  std::string code, message;
};
std::optional<ErrorBody> parse_error(std::string_view body);

// Client -> server, each with its req_id.
std::string subscribe_message(std::uint64_t req_id, const std::vector<std::int64_t>& dataref_ids);
std::string unsubscribe_all_message(std::uint64_t req_id);
std::string set_command_message(std::uint64_t req_id, std::int64_t command_id, bool active);

// Server -> client.
struct Result {
  std::uint64_t req_id = 0;
  bool success = false;
  std::string error_code, error_message;
};
// A dataref's value: a number, numbers (an array dataref), or bytes (a data dataref, base64 on
// the wire).
using Value = std::variant<double, std::vector<double>, std::string>;
struct Update {
  std::map<std::int64_t, Value> values;  // by dataref id
};
struct CommandUpdate {
  std::map<std::int64_t, bool> active;  // by command id
};
using Incoming = std::variant<Result, Update, CommandUpdate>;
std::optional<Incoming> parse_incoming(std::string_view text, std::string* why = nullptr);

// RFC 4648 base64 (the data datarefs): the bytes, or nullopt for a malformed text.
std::optional<std::string> decode_base64(std::string_view text);
// A data dataref as text: its bytes up to the first NUL (C strings padded with zeros).
std::string text_of(std::string_view bytes);

}  // namespace pb::xplane::web
