#pragma once
// What `check` does to a loaded panel, in one place: its link sections (sim.xplane,
// share.mqtt) read, PanelRuntime::build (device settings and channel binding; nothing is
// opened), and the warnings that need the built runtime. `check`, a reload, the console's save
// and the tests all ask this.
#include <memory>
#include <optional>
#include <string>

#include "config/panel_config.hpp"
#include "daemon/runtime/panel_runtime.hpp"
#include "diag/diagnostic.hpp"
#include "links/mqtt/share_config.hpp"
#include "links/xplane/udp/xplane_config.hpp"

namespace boost::asio {
class io_context;
}

namespace pb::daemon {

struct CheckedPanel {
  bool ok = false;  // no error (warnings may stand)
  std::optional<xplane::XPlaneConfig> xplane;
  std::optional<mqtt::ShareConfig> share;
  std::unique_ptr<PanelRuntime> runtime;  // built, never started (on `loop`)
};

// `loop` is only stored by the runtime (never run here): the caller keeps it alive while it
// keeps the runtime. `base`: the runtime's options (a host's recorder and memory); what the
// link sections ask for (a sim link, what is shared) is set on top.
CheckedPanel check_panel(const config::PanelConfig& panel, boost::asio::io_context& loop, Diagnostics& diags,
                         PanelRuntime::Options base = {});

// The same for a text not yet on disk (the console validates an edit with it before writing).
bool check_panel_text(const std::string& text, const std::string& file, Diagnostics& diags);

}  // namespace pb::daemon
