// `panelbridge check FILE...`: everything `run` would do before opening a device.
#include <boost/asio/io_context.hpp>
#include <iostream>

#include "daemon/commands.hpp"
#include "daemon/panel_runtime.hpp"
#include "daemon/xplane_bridge.hpp"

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
    std::cerr << diags.format();
    if (!rt) {
      all_ok = false;
      std::cerr << file << ": invalid (" << diags.error_count() << " error" << (diags.error_count() == 1 ? "" : "s")
                << ")\n";
      continue;
    }
    std::cout << file << ": ok (panel " << panel->panel << ": " << panel->devices.size() << " devices, "
              << panel->inputs.size() << " inputs, " << panel->animations.size() << " animations, "
              << panel->outputs.size() << " outputs"
              << (panel->text_outputs.empty() ? "" : ", " + std::to_string(panel->text_outputs.size()) + " text outputs")
              << ")\n";
  }
  return all_ok ? 0 : 2;
}

}  // namespace pb::daemon
