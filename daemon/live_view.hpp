#pragma once
// The demo's terminal view of a running panel: inputs, datarefs, block angles and outputs.
// On a terminal it redraws in place; otherwise it prints plain periodic lines (logs, CI).
#include <cstdio>
#include <string>

#include "daemon/panel_runtime.hpp"

namespace pb::daemon {

// The whole table as text (one frame).
std::string render_view(const RuntimeView& view, double t);
// One line, for when stdout is not a terminal.
std::string render_line(const RuntimeView& view, double t);

class LiveView {
 public:
  explicit LiveView(std::FILE* out);
  void show(const PanelRuntime& rt);

 private:
  std::FILE* out_;
  bool tty_;
  double last_line_ = -1;
};

}  // namespace pb::daemon
