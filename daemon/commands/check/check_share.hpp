#pragma once
// `check --devices` and the share link: the broker reached and accepting this panel (TLS,
// username, password), with what the panel gives and takes; nothing is published.
#include <iosfwd>
#include <string>
#include <vector>

#include "config/panel_config.hpp"
#include "links/mqtt/share_config.hpp"

namespace pb::daemon {

// True when the broker accepted a connection within `wait` seconds; a line to `out` saying so
// and what is given and taken, or an error at share.mqtt.broker's FILE:LINE:COL.
bool check_share(const config::PanelConfig& panel, const mqtt::ShareConfig& share, const std::vector<std::string>& gives,
                 const std::vector<std::string>& takes, Diagnostics& diags, std::ostream& out, double wait = 3.0);

}  // namespace pb::daemon
