#include "daemon/validate/panel_check.hpp"

#include <boost/asio/io_context.hpp>

#include "daemon/validate/check_warnings.hpp"

namespace pb::daemon {

CheckedPanel check_panel(const config::PanelConfig& panel, boost::asio::io_context& loop, Diagnostics& diags,
                         PanelRuntime::Options options) {
  CheckedPanel c;
  bool sim_invalid = false, share_invalid = false;
  c.xplane = xplane::read_xplane_section(panel, diags, &sim_invalid);
  c.share = mqtt::read_share_section(panel, diags, &share_invalid);
  if (sim_invalid || share_invalid) return c;
  options.sim_link = c.xplane.has_value();
  if (c.share) options.share_publish = c.share->publish, options.share_subscribe = c.share->subscribe;
  c.runtime = PanelRuntime::build(panel, loop, std::move(options), diags);
  if (!c.runtime) return c;
  add_check_warnings(panel, *c.runtime, c.xplane.has_value(), c.xplane && c.xplane->web.has_value(), diags);
  c.ok = !diags.has_errors();
  return c;
}

bool check_panel_text(const std::string& text, const std::string& file, Diagnostics& diags) {
  auto panel = config::load_panel_text(text, file, diags);
  if (!panel) return false;
  boost::asio::io_context loop;  // never run: nothing is opened
  return check_panel(*panel, loop, diags).runtime != nullptr && !diags.has_errors();
}

}  // namespace pb::daemon
