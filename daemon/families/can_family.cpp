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
}  // namespace

const DriverFamily& can_family() {
  static const DriverFamily f{
      .name = "can",
      .summary = "SocketCAN interface: DBC-style signals and the CANaerospace profile (raw socket in the loop)",
      .keys = &can::can_keys(),
      .parse = [](config::MapReader& r) -> std::optional<std::any> {
        if (auto s = can::parse_can_settings(r)) return std::any(std::move(*s));
        return std::nullopt;
      },
      .create = [](const std::string& device, const std::any& settings, const DriverContext&) {
        return can::make_can_driver(device, std::any_cast<const can::CanSettings&>(settings));
      },
      .udev_rules = [](const std::any&) { return std::string("# a network interface, no device node"); },
      .drop_in = &kCan,
      .listing = &kListing,
  };
  return f;
}

}  // namespace pb::daemon
