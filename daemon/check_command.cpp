// `panelbridge check FILE...`: everything `run` would do before opening a device; with
// --devices, also open them and check the channels the panel names (check_devices.hpp).
#include <boost/asio/io_context.hpp>
#include <iostream>
#include <sstream>

#include "daemon/check_devices.hpp"
#include "daemon/commands.hpp"
#include "daemon/panel_runtime.hpp"
#include "daemon/xplane_bridge.hpp"
#include "diag/plural.hpp"

namespace pb::daemon {

int run_check(const CheckArgs& args) {
  bool all_ok = true;
  for (const auto& file : args.files) {
    Diagnostics diags;
    auto panel = config::load_panel(file, diags);
    std::unique_ptr<PanelRuntime> rt;
    boost::asio::io_context loop;  // never run: nothing is opened
    bool sim_invalid = false;
    if (panel) parse_sim_section(*panel, diags, &sim_invalid);
    if (panel) rt = PanelRuntime::build(*panel, loop, {}, diags);
    if (sim_invalid) rt.reset();
    bool valid = rt != nullptr;
    // --devices: only a valid file is opened (nothing is written to any device).
    std::ostringstream opened;
    if (valid && args.devices) {
      rt.reset();  // its drivers were never started; the check opens its own
      valid = check_devices(*panel, diags, opened);
    }
    std::cerr << diags.format();
    if (!valid) {
      all_ok = false;
      std::cerr << file << ": invalid (" << count_of(diags.error_count(), "error") << ")\n";
      continue;
    }
    std::cout << opened.str() << file << ": ok (panel " << panel->panel << ": " << count_of(panel->devices.size(), "device")
              << ", " << count_of(panel->inputs.size(), "input") << ", " << count_of(panel->animations.size(), "animation")
              << ", " << count_of(panel->outputs.size(), "output") << (args.devices ? ", devices opened" : "") << ")\n";
  }
  return all_ok ? 0 : 2;
}

}  // namespace pb::daemon
