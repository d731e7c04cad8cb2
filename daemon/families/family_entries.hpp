#pragma once
// Each family's entry (daemon/families/<family>_family.cpp), and what several of them share:
// the udev matches of serial ports and GPIO chips, and the listings of serial ports and GPIO
// chips. Internal to daemon/families.
#include <any>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>

#include "daemon/families/families.hpp"

namespace pb::daemon {

DriverFamily sim_family();
DriverFamily hid_family();
DriverFamily modbus_family();
DriverFamily can_family();
DriverFamily gpio_family();
DriverFamily maestro_family();
DriverFamily pca9685_family();
DriverFamily stepper_family();
DriverFamily mobiflight_family();

// An entry, made from its key table (whose `family` is the family's name, so the name is
// written once), its one-line summary for `devices`, and the three functions that speak of its
// own settings type: the reader, the maker and the udev rule. The entry holds the settings in
// the std::any that DriverFamily passes around; the wrappers below put them in and take them
// out again, so the any_cast is written once and names the type the reader returned (deduced
// from the functions, which must agree on it).
// A maker takes the device's name and settings, plus the run's DriverMemory when its driver
// keeps something across a reload (gpio, stepper, mobiflight) or the whole DriverContext (sim).
struct EntryExtras {
  const DropIn* drop_in = nullptr;
  const DeviceListing* listing = nullptr;
};

namespace entry_detail {
using DriverPtr = std::unique_ptr<drivers::Driver>;
using Memory = std::shared_ptr<drivers::DriverMemory>;

template <class S>
S settings_of(std::optional<S> (*)(config::MapReader&));
template <class S>
S settings_of(DriverPtr (*)(std::string, const S&));
template <class S>
S settings_of(DriverPtr (*)(std::string, const S&, Memory));
template <class S>
S settings_of(DriverPtr (*)(std::string, const S&, const DriverContext&));
template <class S>
S settings_of(std::string (*)(const S&));

template <class S>
DriverPtr make(DriverPtr (*maker)(std::string, const S&), const std::string& device, const S& s, const DriverContext&) {
  return maker(device, s);
}
template <class S>
DriverPtr make(DriverPtr (*maker)(std::string, const S&, Memory), const std::string& device, const S& s,
               const DriverContext& context) {
  return maker(device, s, context.memory);
}
template <class S>
DriverPtr make(DriverPtr (*maker)(std::string, const S&, const DriverContext&), const std::string& device, const S& s,
               const DriverContext& context) {
  return maker(device, s, context);
}

template <auto Parse>
std::optional<std::any> parse_as(config::MapReader& r) {
  if (auto s = Parse(r)) return std::any(std::move(*s));
  return std::nullopt;
}

template <auto Make>
DriverPtr create_as(const std::string& device, const std::any& settings, const DriverContext& context) {
  using Settings = decltype(settings_of(Make));
  return make(Make, device, std::any_cast<const Settings&>(settings), context);
}

template <auto Rule>
std::string udev_rule_as(const std::any& settings) {
  using Settings = decltype(settings_of(Rule));
  return Rule(std::any_cast<const Settings&>(settings));
}
}  // namespace entry_detail

template <auto Parse, auto Make, auto Rule>
DriverFamily typed_family(const config::KeyTable& keys, std::string summary, EntryExtras extras = {}) {
  using Settings = decltype(entry_detail::settings_of(Parse));
  static_assert(std::is_same_v<Settings, decltype(entry_detail::settings_of(Make))> &&
                    std::is_same_v<Settings, decltype(entry_detail::settings_of(Rule))>,
                "a family's reader, maker and udev rule speak of one settings type");
  return {.name = std::string(keys.family),
          .summary = std::move(summary),
          .keys = &keys,
          .parse = entry_detail::parse_as<Parse>,
          .create = entry_detail::create_as<Make>,
          .udev_rules = entry_detail::udev_rule_as<Rule>,
          .drop_in = extras.drop_in,
          .listing = extras.listing};
}

// A serial port: /dev/ttyUSB0 by its kernel name, a /dev/serial/by-id/... link by the link.
std::string tty_udev_rule(const std::string& port);
// gpiochip0, /dev/gpiochip0 or 0 name one node; a label (pinctrl-bcm2835) is not a udev
// attribute of the character device, so it gets every chip, said in a comment.
std::string gpio_udev_rule(const std::string& chip);
// The rule of the chip a gpio or stepper device's settings name (their `chip:`).
template <class Settings>
std::string chip_udev_rule(const Settings& settings) {
  return gpio_udev_rule(settings.chip);
}
// A udev match value: quotes and backslashes are not allowed inside.
bool udev_safe(const std::string& s);
std::string hex4(std::uint16_t v);

// `devices` sections several families share.
const DeviceListing& serial_port_listing();  // Maestros, Modbus RTU adapters
const DeviceListing& gpio_chip_listing();    // gpio, stepper

}  // namespace pb::daemon
