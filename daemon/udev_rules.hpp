#pragma once
// udev rules for the devices of one panel (see udev_rules_command.cpp).
#include <string>
#include <vector>

#include "daemon/driver_registry.hpp"

namespace pb::daemon {

std::string udev_rules_for(const config::PanelConfig& panel, const std::vector<ParsedDevice>& devices,
                           const std::string& group);

}  // namespace pb::daemon
