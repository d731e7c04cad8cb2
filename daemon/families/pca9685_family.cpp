// driver: pca9685, a PCA9685 servo/PWM controller on a Linux I2C bus.
#include <filesystem>

#include "daemon/families/device_discovery.hpp"
#include "daemon/families/family_entries.hpp"
#include "drivers/pca9685/pca9685_driver.hpp"
#include "drivers/pca9685/pca9685_settings.hpp"

namespace pb::daemon {

namespace {
const DeviceListing kListing{[](bool) {
  return found_section("I2C buses", "i2c", discover_i2c_buses(),
                       "none found (load i2c-dev: modprobe i2c-dev; on a Raspberry Pi enable I2C)");
}};
}  // namespace

const DriverFamily& pca9685_family() {
  static const DriverFamily f{
      .name = "pca9685",
      .summary = "PCA9685 16-channel servo/PWM controller on a Linux I2C bus (/dev/i2c-N, i2c-dev ioctls)",
      .keys = &i2c::pca9685_keys(),
      .parse = [](config::MapReader& r) -> std::optional<std::any> {
        if (auto s = i2c::parse_pca9685_settings(r)) return std::any(std::move(*s));
        return std::nullopt;
      },
      .create = [](const std::string& device, const std::any& settings, const DriverContext&) {
        return i2c::make_pca9685_driver(device, std::any_cast<const i2c::Pca9685Settings&>(settings));
      },
      .udev_rules = [](const std::any& settings) {
        const auto& bus = std::any_cast<const i2c::Pca9685Settings&>(settings).bus;
        return "SUBSYSTEM==\"i2c-dev\", KERNEL==\"" + std::filesystem::path(bus).filename().string() + "\"";
      },
      .listing = &kListing,
  };
  return f;
}

}  // namespace pb::daemon
