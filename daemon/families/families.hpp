#pragma once
// The driver families the daemon knows, one entry each (daemon/families/<family>_family.cpp):
// everything the daemon does with a family goes through its entry, so a family's name is
// written once in the daemon. Adding a family is one file here and one line in families.cpp.
//   keys + parse      its device settings (errors with FILE:LINE:COL, nothing opened);
//   create            the driver (what `run` starts and `check --devices` opens);
//   udev_rules        the udev match of one device's node (`udev-rules`);
//   drop_in           a systemd drop-in its devices need beyond the unit's sandbox;
//   listing           what `devices` shows of what is plugged in (one listing may serve several
//                     families: the serial ports are the Maestros' and the Modbus RTU adapters').
#include <any>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "config/panel_config.hpp"
#include "config/yaml_reader.hpp"
#include "drivers/common/driver.hpp"
#include "drivers/sim/output_recorder.hpp"

namespace pb::daemon {

// What every driver of one run shares.
struct DriverContext {
  drivers::Clock::time_point epoch;
  std::shared_ptr<sim::OutputRecorder> recorder;
  // Outlives reloads (owned by the host): what drivers hand to their successors.
  std::shared_ptr<drivers::DriverMemory> memory;
};

// A systemd drop-in (systemd/NAME) a family's devices need: the unit allows only AF_UNIX and
// AF_INET(6).
struct DropIn {
  const char* file;
  const char* why;  // what happens without it
};

// One section of `panelbridge devices`: its text (the title, what is found, each with the
// line to paste under `devices:`); `channels` is --channels.
struct DeviceListing {
  std::function<std::string(bool channels)> print;
};

struct DriverFamily {
  std::string name;
  std::string summary;
  // Its device keys (config/section_keys.hpp): what parse() reads, what `panelbridge schema`
  // writes, what the README documents. The table's `family` is `name`.
  const config::KeyTable* keys = nullptr;
  // Typed settings (in a std::any) or nullopt; errors go to the reader's diagnostics.
  std::function<std::optional<std::any>(config::MapReader&)> parse;
  // Throws std::runtime_error with a message naming the device when it cannot be created.
  std::function<std::unique_ptr<drivers::Driver>(const std::string& device, const std::any& settings,
                                                 const DriverContext& context)>
      create;
  // The udev rule lines matching one device's node (each rule line gets the group and mode
  // appended by `udev-rules`; lines starting with '#' are comments); "" when it has no node.
  std::function<std::string(const std::any& settings)> udev_rules;
  const DropIn* drop_in = nullptr;
  const DeviceListing* listing = nullptr;
};

const std::vector<DriverFamily>& driver_families();
const DriverFamily* find_driver_family(std::string_view name);

// A device's settings read by its family: what `check` validates and `run` creates from.
struct ParsedDevice {
  const config::DeviceSpec* spec = nullptr;
  const DriverFamily* family = nullptr;
  std::any settings;
};
// Reads every device of the panel; errors (unknown driver, bad settings) into diags.
std::vector<ParsedDevice> parse_devices(const config::PanelConfig& panel, Diagnostics& diags);
// The driver of a parsed device (nothing opened yet), or nullptr when its family cannot create
// it: then the reason is an error at the device's entry (what `run` and `check --devices` say).
std::unique_ptr<drivers::Driver> create_driver(const ParsedDevice& device, const DriverContext& context,
                                               Diagnostics& diags);

}  // namespace pb::daemon
