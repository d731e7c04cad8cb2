#include "drivers/modbus/read_planner.hpp"

#include <algorithm>
#include <tuple>

namespace pb::modbus {

PlanLimits limits_of(const ModbusSettings& s) {
  return {s.max_read_registers, s.max_read_bits, s.merge_gap_registers, s.merge_gap_bits};
}

std::vector<PlannedRead> plan_reads(const std::vector<ChannelSettings>& channels,
                                    const std::vector<std::size_t>& which, const PlanLimits& limits) {
  std::vector<std::size_t> order = which;
  auto key = [&](std::size_t i) {
    const auto& c = channels[i];
    return std::tuple(c.unit, int(c.table), c.poll_hz, c.address);
  };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });

  std::vector<PlannedRead> plan;
  int end = 0;  // one past the last register of the current request
  for (std::size_t i : order) {
    const auto& c = channels[i];
    const bool bits = is_bit_table(c.table);
    const int limit = bits ? limits.max_bits : limits.max_registers;
    const int gap = bits ? limits.gap_bits : limits.gap_registers;
    const int c_end = c.address + span_of(c);
    if (!plan.empty()) {
      auto& r = plan.back();
      const bool same_group = r.unit == c.unit && r.table == c.table && r.poll_hz == c.poll_hz;
      const int new_end = std::max(end, c_end);
      if (same_group && c.address - end <= gap && new_end - r.start <= limit) {
        r.count = new_end - r.start;
        end = new_end;
        r.channels.push_back(i);
        continue;
      }
    }
    plan.push_back({c.unit, c.table, c.address, span_of(c), c.poll_hz, {i}});
    end = c_end;
  }
  return plan;
}

std::pair<PlannedRead, PlannedRead> split_read(const PlannedRead& read, const std::vector<ChannelSettings>& channels) {
  auto part = [&](std::size_t from, std::size_t to) {
    PlannedRead r{read.unit, read.table, 0, 0, read.poll_hz, {}};
    int start = 0, end = 0;
    for (std::size_t i = from; i < to; ++i) {
      const auto& c = channels[read.channels[i]];
      start = i == from ? c.address : std::min(start, c.address);
      end = i == from ? c.address + span_of(c) : std::max(end, c.address + span_of(c));
      r.channels.push_back(read.channels[i]);
    }
    r.start = start;
    r.count = end - start;
    return r;
  };
  const std::size_t half = read.channels.size() / 2;
  return {part(0, half), part(half, read.channels.size())};
}

}  // namespace pb::modbus
