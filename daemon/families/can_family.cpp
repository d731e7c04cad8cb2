// driver: can, a SocketCAN interface (raw socket in the loop).
#include "daemon/families/device_discovery.hpp"
#include "daemon/families/family_entries.hpp"
#include "drivers/can/can_driver.hpp"
#include "drivers/can/can_settings.hpp"

namespace pb::daemon {

namespace {
// SocketCAN is AF_CAN, which the unit's RestrictAddressFamilies= does not allow.
constexpr DropIn kCan{"can.conf", "SocketCAN: without it the device stays offline"};
const DeviceListing kListing{[](bool) {
  return found_section("CAN interfaces", "can", discover_can_interfaces(),
                       "none found (ip link shows them; bring one up with ip link set can0 up type can bitrate 500000)");
}};
std::string can_rule(const can::CanSettings&) { return "# a network interface, no device node"; }
}  // namespace

DriverFamily can_family() {
  return typed_family<&can::parse_can_settings, &can::make_can_driver, &can_rule>(
      can::can_keys(), "SocketCAN interface: DBC-style signals and the CANaerospace profile (raw socket in the loop)",
      {.drop_in = &kCan, .listing = &kListing});
}

}  // namespace pb::daemon
