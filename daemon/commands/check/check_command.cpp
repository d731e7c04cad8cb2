// `panelbridge check [--strict] [--datarefs FILE] [--devices] FILE...`: everything `run` would
// do before opening a device, then the warnings (check_warnings.hpp), given X-Plane's
// DataRefs.txt the datarefs (check_datarefs.hpp), and with --devices the devices opened and
// their channels checked (check_devices.hpp). Every error and warning is printed with its
// source line and a caret (the one-line form is what the daemon logs).
#include <algorithm>
#include <boost/asio/io_context.hpp>
#include <iostream>
#include <sstream>
#include <tuple>

#include "config/yaml_reader.hpp"
#include "daemon/validate/check_datarefs.hpp"
#include "daemon/commands/check/check_devices.hpp"
#include "daemon/commands/check/check_share.hpp"
#include "daemon/validate/check_warnings.hpp"
#include "daemon/validate/panel_check.hpp"
#include "daemon/commands/check/check_command.hpp"
#include "daemon/families/families.hpp"
#include "daemon/service/log.hpp"
#include "daemon/runtime/panel_runtime.hpp"
#include "daemon/validate/source_texts.hpp"
#include "links/xplane/udp/xplane_config.hpp"
#include "diag/plural.hpp"

namespace pb::daemon {

namespace {

// Everything `check` reports about one panel file; true if it is valid. `opened` gets a line
// per device --devices opened.
bool check_one(const std::string& file, const CheckArgs& args, Diagnostics& diags,
               std::optional<config::PanelConfig>& panel, std::ostream& opened) {
  config::PanelConfig partial;
  panel = config::load_panel(file, diags, &partial);
  if (!panel) {
    // Every error at once: the devices' own settings too, though the rest failed (a device
    // without driver: is reported already).
    std::erase_if(partial.devices, [](const config::DeviceSpec& d) { return d.driver.empty(); });
    parse_devices(partial, diags);
    return false;
  }
  std::optional<xplane::XPlaneConfig> xplane;
  std::optional<mqtt::ShareConfig> share;
  std::vector<std::string> gives, takes;
  {
    boost::asio::io_context loop;  // never run: nothing is opened
    auto checked = check_panel(*panel, loop, diags);
    if (!checked.runtime || diags.has_errors()) return false;
    xplane = checked.xplane;
    share = checked.share;
    for (auto id : checked.runtime->shared_gives()) gives.push_back(checked.runtime->names().name(id));
    for (auto id : checked.runtime->shared_takes()) takes.push_back(checked.runtime->names().name(id));
  }  // its drivers were never started; --devices opens its own
  if (args.datarefs)
    check_datarefs(*panel, *args.datarefs, {*args.datarefs, 0, 0}, diags);
  else if (xplane && !xplane->datarefs.empty())
    check_datarefs(*panel, xplane->datarefs, config::pos_of((*panel->xplane)["datarefs"], panel->file), diags);
  if (args.strict) diags.warnings_to_errors();
  // --devices: only a valid file is opened (nothing is written to any device).
  if (diags.has_errors()) return false;
  if (!args.devices) return true;
  const bool devices_ok = check_devices(*panel, diags, opened);
  return (!share || check_share(*panel, *share, gives, takes, diags, opened)) && devices_ok;
}

// By file (in the order each first appears), then line and column: the panel read top to
// bottom, whichever check found what.
void sort_by_place(Diagnostics& diags) {
  std::vector<std::string> files;
  for (const auto& d : diags.items())
    if (std::find(files.begin(), files.end(), d.where.file) == files.end()) files.push_back(d.where.file);
  auto items = diags.items();
  auto rank = [&](const Diagnostic& d) {
    return std::tuple(std::find(files.begin(), files.end(), d.where.file) - files.begin(), d.where.line, d.where.column);
  };
  std::stable_sort(items.begin(), items.end(), [&](const auto& a, const auto& b) { return rank(a) < rank(b); });
  diags.clear();
  for (auto& d : items) diags.add(std::move(d));
}

}  // namespace

int run_check(const CheckArgs& args) {
  bool all_ok = true;
  SourceTexts texts;
  for (const auto& file : args.files) {
    Diagnostics diags;
    std::optional<config::PanelConfig> panel;
    std::ostringstream opened;
    const bool ok = check_one(file, args, diags, panel, opened);
    sort_by_place(diags);
    std::cerr << render_all(diags, texts, log::colour_active());
    if (!ok) {
      all_ok = false;
      std::cerr << file << ": invalid (" << count_of(diags.error_count(), "error") << ")\n";
      continue;
    }
    std::cout << opened.str() << file << ": ok (panel " << panel->panel << ": " << count_of(panel->devices.size(), "device")
              << ", " << count_of(panel->inputs.size(), "input") << ", " << count_of(panel->animations.size(), "animation")
              << ", " << count_of(panel->outputs.size(), "output")
              << (panel->text_outputs.empty() ? "" : ", " + count_of(panel->text_outputs.size(), "text output"))
              << (args.devices ? ", devices opened" : "") << ")\n";
  }
  return all_ok ? 0 : 2;
}

}  // namespace pb::daemon
