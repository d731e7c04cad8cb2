#include "daemon/commands/check/check_share.hpp"

#include <ostream>

#include "config/yaml_reader.hpp"
#include "links/mqtt/broker_probe.hpp"

namespace pb::daemon {

namespace {
std::string names(const std::vector<std::string>& list) {
  std::string s;
  for (const auto& n : list) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}
}  // namespace

bool check_share(const config::PanelConfig& panel, const mqtt::ShareConfig& share, const std::vector<std::string>& gives,
                 const std::vector<std::string>& takes, Diagnostics& diags, std::ostream& out, double wait) {
  const auto wait_ms = std::chrono::milliseconds(static_cast<long>(wait * 1000));
  if (auto why = mqtt::probe_broker(share, panel.panel, wait_ms)) {
    diags.error(config::pos_of((*panel.share_mqtt)["broker"], panel.file), "share link: " + *why + " (--devices)");
    return false;
  }
  out << "  share link (mqtt): the broker at " << share.broker.text() << " accepts this panel; gives "
      << gives.size() << " (" << names(gives) << "), takes " << takes.size() << " (" << names(takes) << ")\n";
  return true;
}

}  // namespace pb::daemon
