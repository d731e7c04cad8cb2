// driver: hid, USB HID devices through Linux hidraw.
#include <filesystem>

#include "daemon/families/device_discovery.hpp"
#include "daemon/families/family_entries.hpp"
#include "diag/plural.hpp"
#include "drivers/hid/hid_driver.hpp"
#include "drivers/hid/hid_enumeration.hpp"
#include "drivers/hid/hid_settings.hpp"

namespace pb::daemon {

namespace {

// Found at once when plugged in needs udev's netlink socket, which the unit does not allow.
constexpr DropIn kHotplug{"hid-hotplug.conf", "found the moment it is plugged in: without it, by retries"};

std::string hid_rule(const hid::HidSettings& settings) {
  const auto& m = settings.match;
  std::string rule = "SUBSYSTEM==\"hidraw\"";
  if (m.vid) rule += ", ATTRS{idVendor}==\"" + hex4(*m.vid) + "\"";
  if (m.pid) rule += ", ATTRS{idProduct}==\"" + hex4(*m.pid) + "\"";
  if (m.serial && udev_safe(*m.serial)) rule += ", ATTRS{serial}==\"" + *m.serial + "\"";
  if (m.path) rule += ", KERNEL==\"" + std::filesystem::path(*m.path).filename().string() + "\"";
  return rule;
}

std::string hid_listing(bool channels) {
  const auto hid = hid::list_hid_devices();
  std::string out = "\nHID devices (" + std::to_string(hid.size()) + "):\n";
  int n = 0;
  for (const auto& d : hid) {
    out += "  " + d.path + "  " + (d.name.empty() ? "(no name)" : d.name) + "\n    hid" + std::to_string(++n) + ": " +
           hid_snippet(d) + "\n";
    if (!d.error.empty()) out += "    channels unknown: " + d.error + "\n";
    if (channels)
      for (const auto& line : d.channel_lines) out += "    " + line + "\n";
    else if (!d.channels.empty())
      out += "    " + count_of(d.channels.size(), "channel") + " (--channels lists them)\n";
  }
  if (hid.empty()) out += "  none found (are /dev/hidraw* readable by this user?)\n";
  return out;
}

const DeviceListing kListing{hid_listing};

}  // namespace

DriverFamily hid_family() {
  return typed_family<&hid::parse_hid_settings, &hid::make_hid_driver, &hid_rule>(
      hid::hid_keys(), "USB HID device (joystick, throttle, switch panel) through Linux hidraw",
      {.drop_in = &kHotplug, .listing = &kListing});
}

}  // namespace pb::daemon
