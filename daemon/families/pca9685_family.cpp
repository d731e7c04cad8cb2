// driver: pca9685, a PCA9685 servo/PWM controller on a Linux I2C bus.
#include <filesystem>

#include "daemon/families/device_discovery.hpp"
#include "daemon/families/family_entries.hpp"
#include "drivers/pca9685/pca9685_driver.hpp"
#include "drivers/pca9685/pca9685_settings.hpp"

namespace pb::daemon {

namespace {
std::string pca9685_rule(const i2c::Pca9685Settings& s) {
  return "SUBSYSTEM==\"i2c-dev\", KERNEL==\"" + std::filesystem::path(s.bus).filename().string() + "\"";
}
const DeviceListing kListing{[](bool) {
  return found_section("I2C buses", "i2c", discover_i2c_buses(),
                       "none found (load i2c-dev: modprobe i2c-dev; on a Raspberry Pi enable I2C)");
}};
}  // namespace

DriverFamily pca9685_family() {
  return typed_family<&i2c::parse_pca9685_settings, &i2c::make_pca9685_driver, &pca9685_rule>(
      i2c::pca9685_keys(), "PCA9685 16-channel servo/PWM controller on a Linux I2C bus (/dev/i2c-N, i2c-dev ioctls)",
      {.listing = &kListing});
}

}  // namespace pb::daemon
