// driver: mobiflight, an Arduino board running the MobiFlight firmware (USB serial, CmdMessenger).
#include "daemon/families/device_discovery.hpp"
#include "daemon/families/family_entries.hpp"
#include "daemon/families/mobiflight_listing.hpp"
#include "drivers/mobiflight/mobiflight_driver.hpp"
#include "drivers/mobiflight/mobiflight_settings.hpp"

namespace pb::daemon {

namespace {
std::string mobiflight_rule(const mobiflight::MobiFlightSettings& m) {
  if (m.port) return tty_udev_rule(*m.port);
  // match: { serial }: the board is found among the USB serial ports of its vendors.
  std::string out = "# match: the board may be behind any Arduino, CH340, Pro Micro or Pico serial port";
  for (const char* vid : {"2341", "2a03", "1a86", "1b4f", "2e8a"})
    out += std::string("\nSUBSYSTEM==\"tty\", ATTRS{idVendor}==\"") + vid + "\"";
  return out;
}
const DeviceListing kListing{[](bool channels) { return list_mobiflight_boards(discover_serial_ports(), channels); }};
}  // namespace

DriverFamily mobiflight_family() {
  return typed_family<&mobiflight::parse_mobiflight_settings, &mobiflight::make_mobiflight_driver, &mobiflight_rule>(
      mobiflight::mobiflight_keys(),
      "Arduino board running the MobiFlight firmware (USB serial, CmdMessenger): buttons, encoders, analog, "
      "LEDs, servos, steppers, 7-segment modules, LCDs",
      {.listing = &kListing});
}

}  // namespace pb::daemon
