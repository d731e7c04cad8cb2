#include "drivers/hid/report_encoder.hpp"

#include <algorithm>
#include <cmath>

#include "drivers/hid/bit_field.hpp"

namespace pb::hid {

ReportEncoder::ReportEncoder(const ReportDescriptor& d, const std::vector<ChannelDef>& channels)
    : targets_(channels.size()) {
  for (const auto& r : d.reports) {
    if (r.type == ReportType::input) continue;
    OutgoingReport o;
    o.type = r.type;
    o.id = r.id;
    o.bytes.assign(1 + (r.bits + 7) / 8, 0);
    o.bytes[0] = r.id;
    reports_.push_back(std::move(o));
  }
  dirty_.assign(reports_.size(), 0);
  for (std::uint32_t c = 0; c < channels.size(); ++c) {
    const ChannelDef& ch = channels[c];
    if (ch.is_input() || ch.kind == ChannelKind::array_usage) continue;
    const ReportItem& it = d.items[ch.item];
    Target t;
    for (std::uint32_t r = 0; r < reports_.size(); ++r)
      if (reports_[r].type == ch.report_type && reports_[r].id == ch.report_id) t.report = r, t.valid = true;
    t.bit_offset = it.bit_offset + ch.element * it.bit_size;
    t.bit_size = it.bit_size;
    t.logical_min = it.logical_min;
    t.logical_max = it.logical_max;
    t.is_signed = it.is_signed();
    t.kind = ch.kind;
    targets_[c] = t;
  }
}

bool ReportEncoder::set(std::uint32_t channel, double value) {
  if (channel >= targets_.size() || !targets_[channel].valid) return false;
  const Target& t = targets_[channel];
  double logical;
  if (t.kind == ChannelKind::raw)
    logical = value;
  else if (t.bit_size == 1)
    logical = value >= 0.5 ? t.logical_max : t.logical_min;
  else if (t.is_signed)
    logical = value * std::max(-double(t.logical_min), double(t.logical_max));
  else
    logical = t.logical_min + value * (double(t.logical_max) - t.logical_min);
  if (std::isnan(logical)) logical = t.logical_min;
  logical = std::clamp(std::round(logical), double(t.logical_min), double(t.logical_max));
  auto v = std::uint32_t(std::int64_t(logical));
  insert_bits(reports_[t.report].bytes.data() + 1, t.bit_offset, t.bit_size, v);
  dirty_[t.report] = 1;
  return true;
}

std::vector<OutgoingReport> ReportEncoder::take_dirty() {
  std::vector<OutgoingReport> out;
  for (std::size_t r = 0; r < reports_.size(); ++r)
    if (dirty_[r]) {
      out.push_back(reports_[r]);
      dirty_[r] = 0;
    }
  return out;
}

std::vector<OutgoingReport> ReportEncoder::all() const { return reports_; }

}  // namespace pb::hid
