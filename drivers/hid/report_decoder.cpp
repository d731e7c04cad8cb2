#include "drivers/hid/report_decoder.hpp"

#include <algorithm>

#include "drivers/hid/bit_field.hpp"

namespace pb::hid {

ReportDecoder::ReportDecoder(const ReportDescriptor& d, const std::vector<ChannelDef>& channels)
    : ids_(d.uses_report_ids), slots_(channels.size()), values_(channels.size(), 0.0), present_(channels.size(), 0) {
  std::fill(std::begin(by_id_), std::end(by_id_), -1);
  for (const auto& r : d.reports) {
    if (r.type != ReportType::input) continue;
    by_id_[r.id] = int(reports_.size());
    reports_.push_back({r.id, (r.bits + 7) / 8, {}});
  }
  for (std::uint32_t c = 0; c < channels.size(); ++c) {
    const ChannelDef& ch = channels[c];
    if (!ch.is_input()) continue;
    const ReportItem& it = d.items[ch.item];
    Slot s{};
    s.bit_offset = it.bit_offset;
    s.bit_size = it.bit_size;
    s.count = it.count;
    s.logical_min = it.logical_min;
    s.logical_max = it.logical_max;
    s.physical_min = it.physical_min;
    s.physical_max = it.physical_max;
    s.is_signed = it.is_signed();
    s.relative = it.is_relative();
    s.null_state = it.has_null_state();
    s.kind = ch.kind;
    s.element = ch.element;
    if (it.is_variable()) s.bit_offset += ch.element * it.bit_size;
    double span = double(it.logical_max) - double(it.logical_min);
    if (s.is_signed)
      s.scale = 1.0 / std::max(1.0, std::max(-double(it.logical_min), double(it.logical_max)));
    else
      s.scale = span > 0 ? 1.0 / span : 1.0;
    slots_[c] = s;
    int r = by_id_[ch.report_id];
    if (r >= 0) reports_[std::size_t(r)].channels.push_back(c);
  }
  std::size_t largest = 0;
  for (const auto& r : reports_) {
    all_.push_back(r.channels);
    largest = std::max(largest, r.bytes);
  }
  padded_.assign(largest, 0);
}

std::size_t ReportDecoder::report_bytes(std::uint8_t id) const {
  const int idx = by_id_[id];
  return idx < 0 ? 0 : reports_[std::size_t(idx)].bytes;
}

std::vector<std::uint8_t> ReportDecoder::report_ids() const {
  std::vector<std::uint8_t> out;
  for (const auto& r : reports_) out.push_back(r.id);
  return out;
}

void ReportDecoder::set_wanted(std::span<const std::uint32_t> channels) {
  std::vector<std::uint8_t> want(values_.size(), 0);
  for (auto c : channels)
    if (c < want.size()) want[c] = 1;
  for (std::size_t r = 0; r < reports_.size(); ++r) {
    reports_[r].channels.clear();
    for (auto c : all_[r])
      if (want[c]) reports_[r].channels.push_back(c);
  }
}

void ReportDecoder::decode_channel(std::uint32_t c, const std::uint8_t* data, std::size_t size) {
  const Slot& s = slots_[c];
  if (s.kind == ChannelKind::array_usage) {
    // On if any element of the array holds this usage's index.
    std::int64_t want = std::int64_t(s.logical_min) + s.element;
    bool on = false;
    for (std::uint32_t e = 0; e < s.count && !on; ++e) {
      std::uint32_t u = extract_bits(data, size, s.bit_offset + e * s.bit_size, s.bit_size);
      std::int64_t v = s.is_signed ? sign_extend(u, s.bit_size) : std::int64_t(u);
      on = v == want;
    }
    values_[c] = on ? 1.0 : 0.0;
    present_[c] = 1;
    return;
  }
  std::uint32_t u = extract_bits(data, size, s.bit_offset, s.bit_size);
  std::int64_t v = s.is_signed ? std::int64_t(sign_extend(u, s.bit_size)) : std::int64_t(u);
  bool in_range = v >= s.logical_min && v <= s.logical_max;
  switch (s.kind) {
    case ChannelKind::raw:
      values_[c] = double(v);
      present_[c] = 1;
      break;
    case ChannelKind::hat: {
      present_[c] = 1;
      if (!in_range) {
        values_[c] = -1.0;  // centred: the null state, or out of range on devices without one
        break;
      }
      double steps = double(s.logical_max) - s.logical_min;
      if (s.physical_max > s.physical_min && steps > 0)
        values_[c] = s.physical_min + (double(v) - s.logical_min) * (double(s.physical_max) - s.physical_min) / steps;
      else
        values_[c] = (double(v) - s.logical_min) * 360.0 / (steps + 1);
      break;
    }
    default:
      if (s.relative) {
        values_[c] = double(v);
        present_[c] = 1;
        break;
      }
      if (!in_range && s.null_state) {
        present_[c] = 0;  // hold: the device says it has no value now
        break;
      }
      values_[c] = s.is_signed ? std::clamp(double(v) * s.scale, -1.0, 1.0)
                               : std::clamp((double(v) - s.logical_min) * s.scale, 0.0, 1.0);
      present_[c] = 1;
      break;
  }
}

DecodeResult ReportDecoder::decode(std::span<const std::uint8_t> report) {
  DecodeResult r;
  std::size_t skip = 0;
  std::uint8_t id = 0;
  if (ids_) {
    if (report.empty()) {
      r.error = "empty report";
      return r;
    }
    id = report[0];
    skip = 1;
  }
  r.report_id = id;
  int idx = by_id_[id];
  if (idx < 0) {
    r.error = "input report id " + std::to_string(id) + " is not in the report descriptor";
    return r;
  }
  const Report& rep = reports_[std::size_t(idx)];
  const std::uint8_t* data = report.data() + skip;
  std::size_t size = report.size() - skip;
  if (size < rep.bytes) {
    // What the kernel's HID core does with a short report (hid_report_raw_event): the missing
    // bytes read as zero. Dropping it instead would lose every value it does carry.
    r.padded = rep.bytes - size;
    r.error = "input report " + std::to_string(id) + " has " + std::to_string(size) + " data bytes, the descriptor says " +
              std::to_string(rep.bytes);
    std::copy(data, data + size, padded_.begin());
    std::fill(padded_.begin() + std::ptrdiff_t(size), padded_.begin() + std::ptrdiff_t(rep.bytes), 0);
    data = padded_.data();
    size = rep.bytes;
  }
  for (std::uint32_t c : rep.channels) decode_channel(c, data, size);
  r.ok = true;
  r.channels = rep.channels;
  return r;
}

}  // namespace pb::hid
