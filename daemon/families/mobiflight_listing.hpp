#pragma once
// The `devices` section of MobiFlight boards: every USB serial port of a vendor MobiFlight
// boards use is asked who it is (drivers/mobiflight/board_probe: identity and stored config,
// nothing written, a port another program holds is not opened), and each board is shown with
// its type, name, serial, firmware, port, the `match:` to paste and its config as `board:`
// entries to paste.
#include <string>
#include <vector>

#include "daemon/families/device_discovery.hpp"
#include "drivers/mobiflight/board_session.hpp"

namespace pb::daemon {

std::string list_mobiflight_boards(const std::vector<FoundDevice>& serial_ports, bool channels,
                                   mobiflight::SessionTiming timing = {});

}  // namespace pb::daemon
