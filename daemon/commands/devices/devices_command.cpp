// `panelbridge devices`: the driver families, then what is plugged in and what the panel file
// would call it: each family's listing (daemon/families), each listing once.
#include <algorithm>
#include <iostream>
#include <vector>

#include "daemon/commands/devices/devices_command.hpp"
#include "daemon/families/families.hpp"

namespace pb::daemon {

int run_devices(const DevicesArgs& args) {
  std::cout << "Driver families:\n";
  for (const auto& f : driver_families()) std::cout << "  " << f.name << "  " << f.summary << "\n";
  std::vector<const DeviceListing*> shown;
  for (const auto& f : driver_families()) {
    if (!f.listing || std::find(shown.begin(), shown.end(), f.listing) != shown.end()) continue;
    shown.push_back(f.listing);
    std::cout << f.listing->print(args.channels);
  }
  return 0;
}

}  // namespace pb::daemon
