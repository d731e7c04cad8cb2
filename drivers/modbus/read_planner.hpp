#pragma once
// Which read requests cover a set of input channels. Pure.
//
// Channels of the same unit, table and poll rate are sorted by address and merged into one
// request while the request stays within the protocol limit (125 registers, 2000 bits, or the
// device's smaller setting) and the unused stretch between neighbours is at most the gap
// allowance: reading a few spare registers costs microseconds on the wire, a second request
// costs a whole turnaround (and on RTU two 3.5-character silences).
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "drivers/modbus/settings.hpp"

namespace pb::modbus {

struct PlanLimits {
  int max_registers = 125;
  int max_bits = 2000;
  int gap_registers = 8;
  int gap_bits = 64;
};
PlanLimits limits_of(const ModbusSettings& s);

struct PlannedRead {
  int unit = 1;
  Table table = Table::holding;
  int start = 0;
  int count = 0;                     // registers or bits
  double poll_hz = 10.0;
  std::vector<std::size_t> channels; // indices into the channel list, ascending address
};

// `which` selects the channels to poll (indices into `channels`); order of the result:
// by unit, table, poll rate, address.
std::vector<PlannedRead> plan_reads(const std::vector<ChannelSettings>& channels,
                                    const std::vector<std::size_t>& which, const PlanLimits& limits);

// A merged read the unit refused (an address it does not have, inside the span or in a gap)
// cut in two: the lower half of its channels and the upper half, each spanning only its own
// channels, so the halves that hold no refused address are read again at their rate and the
// refused ones are cut further until a refused channel stands alone. Needs 2 channels or more.
std::pair<PlannedRead, PlannedRead> split_read(const PlannedRead& read, const std::vector<ChannelSettings>& channels);

}  // namespace pb::modbus
