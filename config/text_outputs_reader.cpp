// The `outputs:` entries with `format:`: datarefs as text on a display channel.
//
//   - from: sim/cockpit2/radios/actuators/com1_frequency_hz_833   # one dataref and a printf format
//     to: mega/segment.Com1
//     format: "%07.3f"
//     calibrate: [[0, 0], [1000, 1]]     # optional: the dataref's value -> the number shown
//     park: "----"                       # optional: shown while the value is unknown or stale
//   - from: sim/cockpit2/radios/indicators/nav1_nav_id   # a text (byte) dataref
//     to: mega/lcd.Lcd1
//     format: "NAV1 %-4s"
//     length: 8                          # optional: bytes read over UDP (default 40)
//   - to: mega/lcd.Lcd1                  # or a template; a list is one line per entry
//     format: ["COM1 {sim/cockpit2/radios/actuators/com1_frequency_hz_833*0.001:%07.3f}", "NAV1 {sim/x:%6.2f}"]
#include "config/panel_keys.hpp"
#include "config/panel_sections.hpp"

namespace pb::config {

bool TextOutputSpec::shows_text() const {
  for (const auto& f : text.fields)
    if (f.format.conversion == 's') return true;
  return false;
}

namespace {

// The format's text: a string, or a list of strings (lines, joined with '\n').
std::optional<std::string> format_text(MapReader& r, const PanelConfig& cfg, Diagnostics& diags) {
  auto n = r.node("format", Need::required);
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence() && n.size() > 0) {
    std::string out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      auto line = to_string(n[i], cfg.file, diags, r.key_path("format") + "[" + std::to_string(i) + "]");
      if (!line) return std::nullopt;
      if (i) out += '\n';
      out += *line;
    }
    return out;
  }
  r.error("format", "expected a format such as \"%07.3f\" (with from:), a template such as \"COM1 {sim/x:%07.3f}\", or a list of template lines");
  return std::nullopt;
}

}  // namespace

std::optional<TextOutputSpec> read_text_output(const YAML::Node& node, std::size_t index, PanelConfig& cfg,
                                               Diagnostics& diags) {
  MapReader r(node, cfg.file, diags, "outputs[" + std::to_string(index) + "]", &text_output_keys());
  if (!r.valid()) return std::nullopt;
  const auto errors = diags.error_count();
  TextOutputSpec out;
  out.pos = r.where();
  if (auto to = r.node("to", Need::required); to.IsDefined() && !to.IsNull())
    if (auto ref = read_channel_ref(to, cfg, diags, r.key_path("to"))) out.to = *ref;
  std::optional<std::string> from;
  if (auto n = r.node("from"); n.IsDefined() && !n.IsNull()) {
    from = read_dataref(n, cfg, diags, r.key_path("from"));
    if (!from && diags.error_count() == errors)
      r.error("from", "a text output shows datarefs (or has no from: and a template format)");
  }
  out.format_pos = r.where("format");
  auto text = format_text(r, cfg, diags);
  if (text && r.has("format")) {
    std::string why;
    if (from) {
      // One dataref through a printf format: a template of one field.
      auto f = parse_number_format(*text, &why);
      if (!f) r.error("format", why);
      else out.text = TextTemplate{{{"", std::size_t{0}}}, {{*from, 1.0, *f}}};
    } else {
      std::size_t where = 0;
      auto t = parse_template(*text, &why, &where);
      if (!t) {
        r.error("format", why + " (at character " + std::to_string(where + 1) + " of the format)");
      } else {
        for (const auto& field : t->fields) {
          std::string dwhy;
          if (!parse_dataref_name(field.dataref, &dwhy)) r.error("format", "'" + field.dataref + "' is not a dataref name: " + dwhy);
          else cfg.datarefs->intern(field.dataref);
        }
        out.text = std::move(*t);
      }
    }
    out.label = *text + " -> " + out.to.text();
  }
  if (auto p = r.pairs("calibrate", Need::optional, 2)) {
    if (auto why = calibration_order_problem(*p, "the dataref values (first numbers)", "")) r.error("calibrate", *why);
    else if (!from) r.error("calibrate", "calibrate goes with from: (a template scales a field with {DATAREF*FACTOR:FORMAT})");
    else out.calibrate = *p;
  }
  out.park = r.string("park");
  out.length_pos = r.where("length");
  if (auto n = r.integer("length")) {
    if (!out.shows_text()) r.error("length", "length is for a text dataref shown with %s (e.g. format: \"%s\"); this output shows numbers");
    else out.length = static_cast<int>(*n);
  }
  if (out.shows_text() && !out.calibrate.empty())
    r.error("calibrate", "calibrate maps a number; a text dataref (%s) is shown as it is");
  // A text is never held while its value is stale: the keys of numeric outputs do not apply.
  // Said with what a text output takes instead (rather than as unknown keys).
  bool numeric_key = false;
  for (const char* key : {"on_stale", "slew", "deadband", "limits", "threshold", "off_when_parked"})
    if (node[key]) {
      numeric_key = true;
      r.error_at(node[key], r.key_path(key) + ": " + key +
                                " is for numeric outputs; a text output (format:) takes from, to, format, calibrate, park "
                                "and length "
                                "(and shows dashes while a value is unknown or stale, never an old number)");
    }
  if (!numeric_key) r.finish();
  if (diags.error_count() > errors) return std::nullopt;
  return out;
}

}  // namespace pb::config
