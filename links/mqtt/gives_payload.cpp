#include "links/mqtt/gives_payload.hpp"

#include <nlohmann/json.hpp>

#include "links/mqtt/share_pattern.hpp"

namespace pb::mqtt {

std::string gives_payload(const std::vector<std::string>& names) {
  // replace: never throws (the names were checked as UTF-8 already; this keeps it so if not).
  return nlohmann::json(names).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::optional<std::vector<std::string>> parse_gives_payload(std::string_view payload, std::string* why) {
  auto fail = [&](std::string text) -> std::optional<std::vector<std::string>> {
    if (why) *why = std::move(text);
    return std::nullopt;
  };
  if (payload.empty()) return std::vector<std::string>{};
  if (payload.size() > kMaxGivesPayload) return fail("larger than " + std::to_string(kMaxGivesPayload) + " bytes");
  // No exceptions: a parse error gives a "discarded" value.
  const auto j = nlohmann::json::parse(payload.begin(), payload.end(), nullptr, false);
  if (j.is_discarded()) return fail("not JSON");
  if (!j.is_array()) return fail("not a JSON array of dataref names");
  std::vector<std::string> names;
  names.reserve(j.size());
  for (const auto& e : j) {
    if (!e.is_string()) return fail("an element is not a text: expected [\"cockpit/lamp_test\", ...]");
    const auto& s = e.get_ref<const std::string&>();
    if (auto bad = check_share_name(s, false)) return fail(*bad);
    names.push_back(s);
  }
  return names;
}

}  // namespace pb::mqtt
