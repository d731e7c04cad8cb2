#include "daemon/validate/check_warnings.hpp"

#include <algorithm>
#include <set>

#include "io/number_text.hpp"
#include "obj8/motion.hpp"

namespace pb::daemon {

namespace {

using Kind = drivers::ChannelTraits::Kind;

constexpr const char* kAddSim = "add sim: { xplane: { host: auto } } (the X-Plane link)";

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  return s;
}

drivers::ChannelTraits traits_of(const PanelRuntime& rt, const config::ChannelRef& ref) {
  const auto* d = rt.device(ref.device);
  return d ? d->traits(ref.channel) : drivers::ChannelTraits{};
}

void unfed_outputs(const config::PanelConfig& panel, const PanelRuntime& rt, Diagnostics& diags) {
  std::set<std::string> written;
  for (const auto& in : panel.inputs)
    if (!in.to.empty()) written.insert(in.to);
  // What another panel gives through the share link feeds an output as an input would.
  for (auto id : rt.shared_takes()) written.insert(rt.names().name(id));
  for (std::size_t i = 0; i < panel.outputs.size(); ++i) {
    const auto& out = panel.outputs[i];
    std::vector<std::string> unfed;
    for (auto& d : output_dependencies(panel, out))
      if (!written.count(d)) unfed.push_back(std::move(d));
    if (unfed.empty()) continue;
    const std::string what = unfed.size() == 1 ? unfed.front() : joined(unfed);
    diags.warning(out.from_pos,
                  "outputs[" + std::to_string(i) + "].from: nothing feeds " + what + ": no input writes " +
                      (unfed.size() == 1 ? "it" : "them") + " and the panel has no sim: section, so this output " +
                      (out.park ? "stays at its park value" : "never moves"),
                  std::string(kAddSim) + " to read " + (unfed.size() == 1 ? "it" : "them") +
                      " from X-Plane, or an input with to: " + unfed.front());
  }
}

void commands_without_sim(const config::PanelConfig& panel, Diagnostics& diags) {
  for (std::size_t i = 0; i < panel.inputs.size(); ++i) {
    const auto& in = panel.inputs[i];
    if (in.kind != config::InputKind::command) continue;
    diags.warning(in.command_pos,
                  "inputs[" + std::to_string(i) + "].command: " + in.command +
                      " is never sent: commands go to X-Plane and the panel has no sim: section",
                  kAddSim);
  }
}

void switches_on_axes(const config::PanelConfig& panel, const PanelRuntime& rt, Diagnostics& diags) {
  for (std::size_t i = 0; i < panel.inputs.size(); ++i) {
    const auto& in = panel.inputs[i];
    const bool command = in.kind == config::InputKind::command;
    if (!command && in.kind != config::InputKind::momentary && in.kind != config::InputKind::toggle) continue;
    for (const auto& ref : in.from) {
      if (traits_of(rt, ref).kind != Kind::analog) continue;
      const std::string head = "inputs[" + std::to_string(i) + "].from: " + ref.text() + " is an analog channel";
      if (command)
        diags.warning(ref.pos, head + ": the command fires each time it leaves 0, not at a level",
                      "bind the command to a button channel (or switch a dataref with mode: hysteresis)");
      else
        diags.warning(ref.pos, head + ": as a " + to_string(in.kind) + " switch it is on at every value but 0",
                      "switch it at a level: mode: hysteresis with hysteresis: [off_below, on_above]");
    }
  }
}

// The device units an output can ask for: its limits, else its calibration's ends, else the
// 0/1 of a lamp; nullopt when it passes `from` units through.
std::optional<std::pair<double, double>> reach(const config::OutputSpec& out, SourcePos* at, std::string* key) {
  if (out.limits) {
    *at = out.limits_pos, *key = "limits";
    return out.limits;
  }
  if (!out.calibrate.empty()) {
    double lo = out.calibrate.front().second, hi = lo;
    for (const auto& p : out.calibrate) lo = std::min(lo, p.second), hi = std::max(hi, p.second);
    *at = out.calibrate_pos, *key = "calibrate";
    return std::pair{lo, hi};
  }
  return std::nullopt;
}

void outputs_past_the_device(const config::PanelConfig& panel, const PanelRuntime& rt, Diagnostics& diags) {
  for (std::size_t i = 0; i < panel.outputs.size(); ++i) {
    const auto& out = panel.outputs[i];
    const auto t = traits_of(rt, out.to);
    const std::string path = "outputs[" + std::to_string(i) + "]";
    if (t.input_only)
      diags.warning(out.to.pos,
                    path + ".to: " + out.to.text() + " is an input channel of " + out.to.device +
                        ": what this output writes there goes nowhere",
                    "name one of the device's output channels");
    if (!t.min && !t.max) continue;
    SourcePos at;
    std::string key;
    const auto r = reach(out, &at, &key);
    if (!r) continue;
    const bool low = t.min && r->first < *t.min, high = t.max && r->second > *t.max;
    if (!low && !high) continue;
    const std::string can = rounded_text(t.min.value_or(r->first), 2) + " to " + rounded_text(t.max.value_or(r->second), 2);
    diags.warning(at,
                  path + "." + key + ": " + (key == "limits" ? "[" : "reaches ") + rounded_text(r->first) + ", " +
                      rounded_text(r->second) + (key == "limits" ? "] reach" : "") + " past what " + out.to.text() +
                      " can take: " + t.range_note,
                  "keep the device units within " + can);
  }
}

}  // namespace

std::vector<std::string> output_dependencies(const config::PanelConfig& panel, const config::OutputSpec& out) {
  if (out.source == config::OutputSource::dataref) return {out.dataref};
  const auto* anim = panel.animation(out.animation);
  if (!anim || !anim->model) return {};
  const auto& m = *anim->model;
  std::vector<DatarefId> ids;
  switch (out.source) {
    case config::OutputSource::rotation:
      if (out.axis) ids = obj8::rotation_datarefs(m, anim->block, *out.axis);
      else if (auto a = obj8::moving_rotation_axis(m, anim->block)) ids = obj8::rotation_datarefs(m, anim->block, *a);
      else ids = obj8::frame_datarefs(m, anim->block);
      break;
    case config::OutputSource::translation: ids = obj8::frame_datarefs(m, anim->block); break;
    case config::OutputSource::visible: ids = obj8::visibility_datarefs(m, anim->block); break;
    case config::OutputSource::dataref: break;
  }
  std::vector<std::string> names;
  for (auto id : ids)
    if (id != kNoDataref) names.push_back(panel.datarefs->name(id));
  return names;
}

void held_commands_without_web_api(const config::PanelConfig& panel, Diagnostics& diags) {
  for (std::size_t i = 0; i < panel.inputs.size(); ++i) {
    const auto& in = panel.inputs[i];
    if (in.kind != config::InputKind::command || !in.hold) continue;
    diags.warning(in.hold_pos,
                  "inputs[" + std::to_string(i) + "].hold: " + in.command +
                      " cannot be held over UDP: X-Plane's UDP protocol fires a command once, so it fires once on "
                      "each press",
                  "add web: { url: \"http://127.0.0.1:8086\" } under sim: xplane: (X-Plane's Web API, 12.1.4 or "
                  "newer, holds it while the button is pressed)");
  }
}

// aircraft: without the X-Plane link: nothing says which aircraft is loaded.
void aircraft_without_sim(const config::PanelConfig& panel, Diagnostics& diags) {
  if (panel.aircraft.empty()) return;
  diags.warning(panel.aircraft.front().pos,
                "aircraft: the animations of " + panel.aircraft.front().icao +
                    (panel.aircraft.size() > 1 ? " and the others" : "") +
                    " follow the aircraft X-Plane has loaded, and the panel has no sim: section: the outputs they "
                    "change rest at park",
                "add sim: { xplane: { host: auto } } (the X-Plane link tells the aircraft, acf_ICAO)");
}

void add_check_warnings(const config::PanelConfig& panel, const PanelRuntime& runtime, bool sim_link, bool web_api,
                        Diagnostics& diags) {
  if (!sim_link) {
    unfed_outputs(panel, runtime, diags);
    commands_without_sim(panel, diags);
    aircraft_without_sim(panel, diags);
  } else if (!web_api) {
    held_commands_without_web_api(panel, diags);
  }
  switches_on_axes(panel, runtime, diags);
  outputs_past_the_device(panel, runtime, diags);
}

}  // namespace pb::daemon
