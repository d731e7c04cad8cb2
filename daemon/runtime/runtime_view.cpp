// What a PanelRuntime tells the outside: the datarefs the sim link subscribes and sends, the
// status line, the live view's snapshot, and the recording's own lines (the outputs' header
// and every freshness change) that tests/support/recording_check reads.
#include <filesystem>
#include <nlohmann/json.hpp>

#include "obj8/motion.hpp"

#include "daemon/runtime/runtime_parts.hpp"

namespace pb::daemon {

std::vector<std::string> PanelRuntime::sim_datarefs() const {
  std::vector<std::string> out;
  for (DatarefId id = 0; id < sim_sourced_.size(); ++id)
    if (sim_sourced_[id] && !is_text(id)) out.push_back(names_->name(id));
  return out;
}

std::vector<PanelRuntime::SimText> PanelRuntime::sim_texts() const {
  std::vector<SimText> out;
  for (DatarefId id = 0; id < text_length_.size(); ++id)
    if (text_length_[id] > 0 && sim_sourced_[id]) out.push_back({names_->name(id), text_length_[id]});
  return out;
}

std::vector<std::string> PanelRuntime::followed_datarefs() const {
  std::vector<std::string> out;
  for (const auto& in : inputs_)
    if (in->follows_sim) out.push_back(names_->name(in->dataref));
  return out;
}

std::vector<std::string> PanelRuntime::local_datarefs() const {
  std::vector<std::string> out;
  for (const auto& in : inputs_)
    if (in->dataref != kNoDataref) out.push_back(names_->name(in->dataref));
  return out;
}

RuntimeStatus PanelRuntime::status() const {
  RuntimeStatus s;
  s.devices_total = devices_.size();
  for (const auto& d : devices_) s.devices_online += d->state != drivers::DeviceState::offline;
  s.datarefs = used_datarefs_.size();
  s.sim_live = sim_live_;
  s.last_error = last_error_;
  return s;
}

drivers::Driver* PanelRuntime::device(std::string_view name) const {
  for (const auto& d : devices_)
    if (d->name == name) return d->driver.get();
  return nullptr;
}

RuntimeView PanelRuntime::view() const {
  RuntimeView v;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (const auto& in : inputs_)
    v.inputs.push_back({in->label, in->raw, in->value, in->dataref == kNoDataref ? "" : to_string(fresh_.state(in->dataref))});
  for (DatarefId id : used_datarefs_) v.datarefs.push_back({names_->name(id), bus_.get(id), 0, to_string(fresh_.state(id))});
  for (const auto& a : animations_) {
    const auto b = a->block();
    const auto axis = evaluator_->default_axis(b);
    // An inline `anim:` is named by its animation name; a block of an .obj file also by where.
    std::string label = a->spec->name;
    if (a->spec->source_file != panel_->file)
      label += " (" + std::filesystem::path(a->spec->source_file).filename().string() + " line " +
               std::to_string(model_->blocks[b].line) + ")";
    v.blocks.push_back({label, axis ? evaluator_->rotation_about(b, *axis) : kNaN, evaluator_->visible(b) ? 1.0 : 0.0, ""});
    std::optional<obj8::Vec3> offset;
    if (obj8::moving_translation_axis(*model_, b))
      offset = obj8::Vec3{evaluator_->translation_along(b, {1, 0, 0}), evaluator_->translation_along(b, {0, 1, 0}),
                          evaluator_->translation_along(b, {0, 0, 1})};
    v.block_offsets.push_back(offset);
  }
  for (const auto& out : outputs_) {
    RuntimeView::Row r{out->label, out->from_value, out->chain.device_value(), out->chain.parked() ? "parked" : ""};
    if (out->threshold) {
      r.a = source_value(*out);
      r.state = std::string(out->threshold->lit() ? "lit" : "dark") + (r.state.empty() ? "" : ", " + r.state);
    }
    v.outputs.push_back(std::move(r));
  }
  for (const auto& r : text_->rows()) v.outputs.push_back({r.label, 0, 0, "\"" + r.text + "\"" + (r.waiting ? " (waiting)" : "")});
  for (const auto& d : devices_) v.devices.push_back({d->name, 0, 0, drivers::to_string(d->state)});
  return v;
}

void PanelRuntime::record_outputs(double t) const {
  if (!options_.recorder || !options_.recorder->active()) return;
  auto or_null = [](std::optional<double> v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  for (const auto& out : outputs_) {
    nlohmann::json deps = nlohmann::json::array();
    for (auto id : out->deps) deps.push_back(names_->name(id));
    options_.recorder->record_note(
        t, nlohmann::json{{"output", out->spec->to.text()},
                          {"park", or_null(out->chain.park_device_value())},
                          {"rate", or_null(out->chain.max_device_rate())},
                          {"on_stale", out->spec->hold_when_stale ? "hold" : "park"},
                          {"deps", deps}}
               .dump());
  }
  // What is already known at start (held inputs, values handed over by the sim link).
  for (DatarefId id = 0; id < fresh_.size(); ++id)
    if (fresh_.state(id) != Freshness::unknown) record_freshness(id);
}

void PanelRuntime::record_freshness(DatarefId id) const {
  if (!options_.recorder || !options_.recorder->active()) return;
  options_.recorder->record_note(
      now(), nlohmann::json{{"dataref", names_->name(id)}, {"freshness", to_string(fresh_.state(id))}}.dump());
}

}  // namespace pb::daemon
