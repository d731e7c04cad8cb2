#include "daemon/live_view.hpp"

#include <unistd.h>

#include <cstdio>

namespace pb::daemon {

namespace {
std::string fmt(const char* f, double a, double b = 0) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}
std::string pad(std::string s, std::size_t n) {
  if (s.size() > n) s = s.substr(0, n - 1) + "~";
  s.resize(n, ' ');
  return s;
}
}  // namespace

std::string render_view(const RuntimeView& v, double t) {
  std::string s = "panelbridge demo   t = " + fmt("%.1f s", t) + "   (Ctrl-C stops; outputs park)\n\n";
  s += "DEVICES   ";
  for (const auto& d : v.devices) s += d.label + ": " + d.state + "   ";
  s += "\n\nINPUTS                                          raw          value\n";
  for (const auto& r : v.inputs) s += "  " + pad(r.label, 44) + fmt("%10.2f  %12.4f", r.a, r.b) + "\n";
  s += "\nDATAREFS                                                      value\n";
  for (const auto& r : v.datarefs) s += "  " + pad(r.label, 56) + fmt("%12.4f", r.a) + "\n";
  s += "\nBLOCKS                                       angle (deg)   visible\n";
  for (const auto& r : v.blocks) s += "  " + pad(r.label, 44) + fmt("%12.2f", r.a) + (r.b != 0 ? "      yes" : "       no") + "\n";
  s += "\nOUTPUTS                                            from        device\n";
  for (const auto& r : v.outputs)
    s += "  " + pad(r.label, 44) + fmt("%10.2f  %12.2f", r.a, r.b) + (r.state.empty() ? "" : "  " + r.state) + "\n";
  return s;
}

std::string render_line(const RuntimeView& v, double t) {
  std::string s = fmt("t=%.1f", t);
  for (const auto& r : v.blocks) s += " | " + r.label + " " + fmt("%.1f deg", r.a) + (r.b != 0 ? "" : " hidden");
  for (const auto& r : v.outputs) s += " | " + r.label + " " + fmt("%.1f", r.b);
  return s + "\n";
}

LiveView::LiveView(std::FILE* out) : out_(out), tty_(isatty(fileno(out)) != 0) {}

void LiveView::show(const PanelRuntime& rt) {
  const double t = rt.now();
  if (tty_) {
    // Home the cursor and clear below: the table updates in place without flicker.
    std::fputs("\x1b[H\x1b[J", out_);
    std::fputs(render_view(rt.view(), t).c_str(), out_);
  } else {
    if (last_line_ >= 0 && t - last_line_ < 1.0) return;
    last_line_ = t;
    std::fputs(render_line(rt.view(), t).c_str(), out_);
  }
  std::fflush(out_);
}

}  // namespace pb::daemon
