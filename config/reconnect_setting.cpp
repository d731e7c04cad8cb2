#include "config/reconnect_setting.hpp"

#include <string>

namespace pb::config {

void read_reconnect_ms(MapReader& device, std::chrono::milliseconds& first, std::chrono::milliseconds& longest) {
  if (!device.has("reconnect_ms")) return;
  auto p = device.node("reconnect_ms");
  if (!p.IsSequence() || p.size() != 2) {
    device.error("reconnect_ms", "expected [first, longest] reopen delays in milliseconds, e.g. [250, 5000]");
    return;
  }
  auto a = to_number(p[0], device.file(), device.diags(), device.key_path("reconnect_ms[0]"));
  auto b = to_number(p[1], device.file(), device.diags(), device.key_path("reconnect_ms[1]"));
  if (!a || !b) return;
  if (*a < 10 || *b < *a || *b > 600000) {
    device.error("reconnect_ms", "expected 10 <= first <= longest <= 600000 ms, got [" +
                                     std::to_string(static_cast<long>(*a)) + ", " + std::to_string(static_cast<long>(*b)) + "]");
    return;
  }
  first = std::chrono::milliseconds(static_cast<long>(*a));
  longest = std::chrono::milliseconds(static_cast<long>(*b));
}

}  // namespace pb::config
