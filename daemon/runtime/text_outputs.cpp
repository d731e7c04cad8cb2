#include "daemon/runtime/text_outputs.hpp"

#include <algorithm>
#include <map>

namespace pb::daemon {

std::unique_ptr<TextOutputs> TextOutputs::build(const config::PanelConfig& cfg, const DatarefTable& names,
                                                const DatarefBus& bus, const std::vector<std::string>& texts,
                                                const FreshnessTable& fresh, Devices devices, Diagnostics& diags) {
  std::unique_ptr<TextOutputs> t(new TextOutputs(bus, texts, fresh, std::move(devices)));
  for (const auto& spec : cfg.text_outputs) {
    Output o;
    o.spec = &spec;
    for (const auto& f : spec.text.fields) {
      auto id = names.find(f.dataref);
      if (!id) continue;  // interned by the reader: always there
      o.fields.push_back(*id);
    }
    if (!spec.calibrate.empty()) {
      std::vector<Point> points;
      for (const auto& [x, y] : spec.calibrate) points.push_back({x, y});
      std::string why;
      o.calibrate = PiecewiseLinear::make(points, &why);
      if (!o.calibrate) {
        diags.error(spec.pos, "calibrate: " + why);
        continue;
      }
    }
    auto device = t->devices_.index(spec.to.device);
    if (!device) continue;
    auto r = t->devices_.driver(*device)->bind_text_output(spec.to.channel);
    if (auto* err = std::get_if<std::string>(&r)) {
      // The driver's message names the channel; a driver without text channels does not name itself.
      diags.error(spec.to.pos, err->rfind("device", 0) == 0 ? *err : "device " + spec.to.device + " " + *err);
      continue;
    }
    o.device = *device;
    o.channel = std::get<drivers::ChannelId>(r);
    t->outputs_.push_back(std::move(o));
  }
  return t;
}

std::vector<DatarefId> TextOutputs::datarefs() const {
  std::vector<DatarefId> out;
  for (const auto& o : outputs_) out.insert(out.end(), o.fields.begin(), o.fields.end());
  return out;
}

std::vector<std::pair<DatarefId, int>> TextOutputs::text_datarefs() const {
  std::map<DatarefId, int> length;
  for (const auto& o : outputs_)
    for (std::size_t i = 0; i < o.fields.size(); ++i)
      if (o.spec->text.fields[i].format.text()) length[o.fields[i]] = std::max(length[o.fields[i]], o.spec->length);
  return {length.begin(), length.end()};
}

std::vector<DatarefId> TextOutputs::number_datarefs() const {
  std::vector<DatarefId> out;
  for (const auto& o : outputs_)
    for (std::size_t i = 0; i < o.fields.size(); ++i)
      if (!o.spec->text.fields[i].format.text()) out.push_back(o.fields[i]);
  return out;
}

void TextOutputs::touch_output(std::uint32_t i) {
  if (i >= outputs_.size()) return;
  outputs_[i].touched = true;
  any_touched_ = true;
}

void TextOutputs::touch_device(std::uint32_t d) {
  for (auto& o : outputs_)
    if (o.device == d) o.touched = o.force = true, any_touched_ = true;
}

void TextOutputs::touch_all() {
  for (auto& o : outputs_) o.touched = true;
  any_touched_ = true;
}

std::string TextOutputs::render(Output& o, bool park) const {
  std::vector<FieldValue> values(o.fields.size());
  o.waiting = false;
  for (std::size_t i = 0; i < o.fields.size(); ++i) {
    if (park || !fresh_.fresh(o.fields[i])) {
      o.waiting = true;
      continue;  // unknown or stale: its field shows dashes
    }
    if (o.spec->text.fields[i].format.text()) {
      values[i] = texts_[o.fields[i]];
      continue;
    }
    double v = bus_.get(o.fields[i]);
    if (i == 0 && o.calibrate) v = o.calibrate->eval(v);
    values[i] = v;
  }
  if (o.waiting && o.spec->park) return *o.spec->park;
  return render_template(o.spec->text, values);
}

void TextOutputs::write(Output& o, const std::string& text) {
  if (o.written == text && !o.force) return;
  devices_.driver(o.device)->write_text(o.channel, text);
  devices_.written(o.device);
  o.written = text;
  o.force = false;
  ++writes_;
}

void TextOutputs::update(double t) {
  if (!any_touched_) return;
  any_touched_ = false;
  for (auto& o : outputs_) {
    if (!o.touched) continue;
    o.touched = false;
    o.shown = render(o, false);
    // Just reloaded: the display keeps what the last runtime gave it while the new values come.
    if (o.waiting && t < hold_until_ && !o.force) continue;
    write(o, o.shown);
  }
}

void TextOutputs::park_all() {
  for (auto& o : outputs_) {
    o.shown = render(o, true);
    write(o, o.shown);
  }
}

std::vector<TextOutputs::Row> TextOutputs::rows() const {
  std::vector<Row> out;
  for (const auto& o : outputs_) out.push_back({o.spec->label, o.shown, o.waiting});
  return out;
}

}  // namespace pb::daemon
