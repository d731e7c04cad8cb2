#include "daemon/families/mobiflight_listing.hpp"

#include "drivers/mobiflight/board_channels.hpp"
#include "drivers/mobiflight/board_probe.hpp"

namespace pb::daemon {

std::string list_mobiflight_boards(const std::vector<FoundDevice>& serial_ports, bool channels,
                                   mobiflight::SessionTiming timing) {
  std::vector<std::string> ports;
  for (const auto& p : serial_ports)
    if (mobiflight_vendor(p.usb_vendor)) ports.push_back(p.port.empty() ? p.path : p.port);
  const auto probed = mobiflight::probe_ports(ports, timing);
  std::string boards, others;
  std::size_t n = 0;
  for (const auto& p : probed) {
    if (!p.info) {
      others += "  " + p.port + "  " + (p.problem.empty() ? "no MobiFlight answer" : p.problem) + "\n";
      continue;
    }
    ++n;
    const auto& i = *p.info;
    boards += "  " + p.port + "  " + i.type + " '" + i.name + "', serial " + i.serial + ", firmware " + i.firmware + "\n";
    boards += "    driver: mobiflight, match: { serial: " + i.serial + " }   (or port: " + p.port + ")\n";
    if (!p.config || p.config->devices.empty()) {
      boards += "    its config: empty (give the panel's device a board: list; it is uploaded)\n";
      continue;
    }
    boards += "    board:   # what it holds (keep it as it is, or edit it: the board gets what the panel says)\n";
    for (const auto& d : p.config->devices) boards += "      - " + mobiflight::board_entry_yaml(d) + "\n";
    if (channels)
      for (const auto& c : mobiflight::offered_channels(*p.config))
        boards += std::string("    ") + (c.input ? "in  " : "out ") + c.name + "  (" + c.detail + ")\n";
  }
  std::string out = "\nMobiFlight boards (" + std::to_string(n) + "):\n" + boards;
  if (n == 0) out += "  none found (Arduino, CH340, Pro Micro and Pico serial ports are asked; opening a Mega's port resets it)\n";
  if (!others.empty()) out += "  not MobiFlight boards, or not asked:\n" + others;
  return out;
}

}  // namespace pb::daemon
