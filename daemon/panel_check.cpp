#include "daemon/panel_check.hpp"

#include <boost/asio/io_context.hpp>

#include "daemon/panel_runtime.hpp"
#include "daemon/xplane_bridge.hpp"

namespace pb::daemon {

bool check_panel_text(const std::string& text, const std::string& file, Diagnostics& diags) {
  auto panel = config::load_panel_text(text, file, diags);
  if (!panel) return false;
  bool sim_invalid = false;
  parse_sim_section(*panel, diags, &sim_invalid);
  boost::asio::io_context loop;  // never run: nothing is opened
  auto rt = PanelRuntime::build(*panel, loop, {}, diags);
  return rt && !sim_invalid;
}

}  // namespace pb::daemon
