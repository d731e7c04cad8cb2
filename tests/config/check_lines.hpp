#pragma once
// What `panelbridge check` finds in a panel text, as one-line diagnostics: load, the sim
// section, build (channels bound, nothing opened), then the warnings.
#include <boost/asio/io_context.hpp>

#include "daemon/validate/check_warnings.hpp"
#include "daemon/runtime/panel_runtime.hpp"
#include "daemon/validate/panel_check.hpp"
#include "panel_text.hpp"

namespace pb::config::test {

inline Lines check_lines(const std::string& text, const std::string& file = "p.yaml") {
  Diagnostics d;
  if (auto cfg = load_panel_text(text, file, d)) {
    boost::asio::io_context loop;
    daemon::check_panel(*cfg, loop, d);
  }
  return lines_of(d);
}

}  // namespace pb::config::test
