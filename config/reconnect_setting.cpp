#include "config/reconnect_setting.hpp"

#include <string>

namespace pb::config {

namespace {
constexpr double kLowest = 10, kHighest = 3600000;  // 10 ms .. 1 h

std::string ms(std::chrono::milliseconds v) { return std::to_string(v.count()); }
}  // namespace

const KeyTable& reconnect_keys() {
  static const KeyTable t{
      .id = "reconnect",
      .doc = "how soon a missing device is reopened: the delay doubles from first_ms up to max_ms",
      .keys = {
          {.name = "first_ms", .type = KeyType::integer, .doc = "the first delay, ms", .min = kLowest, .max = kHighest},
          {.name = "max_ms", .type = KeyType::integer, .doc = "the longest delay, ms (at least first_ms)", .min = kLowest,
           .max = kHighest},
      }};
  return t;
}

const KeySpec& reconnect_key() {
  static const KeySpec k{.name = "reconnect", .type = KeyType::table,
                         .doc = "reopening a missing device: { first_ms, max_ms }, the delay doubling up to max_ms "
                                "(250 and 5000 unless the family says otherwise: Modbus 100/5000, MobiFlight 500/10000)",
                         .sub = &reconnect_keys()};
  return k;
}

const KeySpec& reconnect_ms_key() {
  static const KeySpec k{.name = "reconnect_ms", .type = KeyType::custom,
                         .doc = "deprecated: [first, longest] ms; write reconnect: { first_ms, max_ms }",
                         .schema = R"j({"$ref": "#/definitions/reconnect_ms", "deprecated": true})j"};
  return k;
}

void read_reconnect(MapReader& device, Reconnect& r) {
  Reconnect next = r;
  if (device.has("reconnect_ms")) {
    auto p = device.node("reconnect_ms");
    if (!p.IsSequence() || p.size() != 2) {
      device.error("reconnect_ms", "expected [first, longest] reopen delays in milliseconds, e.g. [250, 5000] (better: "
                                   "reconnect: { first_ms: 250, max_ms: 5000 })");
      return;
    }
    auto a = to_number(p[0], device.file(), device.diags(), device.key_path("reconnect_ms[0]"));
    auto b = to_number(p[1], device.file(), device.diags(), device.key_path("reconnect_ms[1]"));
    if (!a || !b) return;
    next.first = std::chrono::milliseconds(static_cast<long>(*a));
    next.max = std::chrono::milliseconds(static_cast<long>(*b));
    device.warning("reconnect_ms", "reconnect_ms is the old form; write reconnect: { first_ms: " + ms(next.first) +
                                       ", max_ms: " + ms(next.max) + " }");
  }
  if (device.has("reconnect")) {
    auto sub = device.map("reconnect");
    if (!sub.valid()) return;
    if (auto v = sub.integer("first_ms")) next.first = std::chrono::milliseconds(*v);
    if (auto v = sub.integer("max_ms")) next.max = std::chrono::milliseconds(*v);
    sub.finish();
  }
  const bool from_old = device.has("reconnect_ms") && !device.has("reconnect");
  const std::string key = from_old ? "reconnect_ms" : "reconnect";
  if (next.first.count() < kLowest || next.max.count() > kHighest || next.max < next.first) {
    device.error(key, "expected 10 <= first_ms <= max_ms <= 3600000, got first_ms " + ms(next.first) + ", max_ms " +
                          ms(next.max));
    return;
  }
  r = next;
}

}  // namespace pb::config
