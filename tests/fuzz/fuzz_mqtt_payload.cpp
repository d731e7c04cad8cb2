// libFuzzer: what arrives from the broker through the share link's pure parsers: a topic (which
// dataref or panel it is), a value's payload (number or text), a panel's status and its gives
// list. Byte 0 splits the input into a topic and a payload and picks the prefix, so both halves
// reach past the first checks. Properties: whatever is accepted is what the writers would have
// written (the topic of the parsed name is the topic; an accepted number is finite and its
// shortest text reads back the same; the gives list's names pass the name check).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "links/mqtt/gives_payload.hpp"
#include "links/mqtt/payload.hpp"
#include "links/mqtt/share_pattern.hpp"
#include "links/mqtt/topics.hpp"

namespace {

using namespace pb::mqtt;

void topic(std::string_view prefix, std::string_view t) {
  std::string why;
  const auto p = parse_topic(prefix, t, &why);
  if (!p) {
    if (why.empty()) __builtin_trap();
    return;
  }
  switch (p->kind) {
    case ParsedTopic::Kind::dataref:
      if (check_share_name(p->name, false) || dataref_topic(prefix, p->name) != t) __builtin_trap();
      if (!matches(p->name, p->name)) __builtin_trap();
      break;
    case ParsedTopic::Kind::panel_status:
      if (panel_topic(prefix, p->name, PanelTopic::status) != t) __builtin_trap();
      break;
    case ParsedTopic::Kind::panel_gives:
      if (panel_topic(prefix, p->name, PanelTopic::gives) != t) __builtin_trap();
      break;
  }
}

void payload(std::string_view d) {
  double v = 0;
  const Refusal r = parse_number_payload(d, &v);
  if (r == Refusal::none) {
    if (!std::isfinite(v)) __builtin_trap();
    double again = 0;
    if (parse_number_payload(number_payload(v), &again) != Refusal::none || again != v) __builtin_trap();
  } else if (r == Refusal::oversized && d.size() <= kMaxNumberPayload) {
    __builtin_trap();
  }
  if (check_text_payload(d) == Refusal::none && (d.size() > kMaxTextPayload || !valid_utf8(d))) __builtin_trap();
  (void)parse_status_payload(d);
  std::string why;
  if (const auto names = parse_gives_payload(d, &why)) {
    for (const auto& n : *names)
      if (check_share_name(n, false)) __builtin_trap();
    if (parse_gives_payload(gives_payload(*names)) != names) __builtin_trap();
  } else if (why.empty()) {
    __builtin_trap();
  }
  // The pattern matcher on arbitrary text: it must end (no blow-up on many stars).
  const auto mid = d.size() / 2;
  (void)matches(d.substr(0, mid), d.substr(mid));
  (void)check_share_name(d, true);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string_view all(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::size_t cut = all.empty() ? 0 : data[0] % (all.size() + 1);
  static constexpr std::string_view kPrefixes[] = {"panelbridge", "home/cockpit", "p"};
  const std::string_view prefix = kPrefixes[(data[0] >> 6) % 3];
  std::string t(prefix);
  t += '/';
  t.append(all.substr(0, cut));
  topic(prefix, t);
  topic(prefix, all.substr(0, cut));
  payload(all.substr(cut));
  return 0;
}
