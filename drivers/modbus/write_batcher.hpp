#pragma once
// Groups due output writes into as few requests as the protocol allows. Pure.
//
// Outputs that are exactly adjacent merge (same unit and table, next address): writing a
// register nobody asked for would overwrite the device's own value there. A gap between two
// due outputs is written through only when every register in it belongs to another output
// whose value is already on the device (a "filler": the same value written again), so one
// change set of outputs at 10 and 12 with an unchanged output at 11 is one request, not two.
// Holding outputs become one "write multiple registers" (<= 123 words), coils one "write
// multiple coils" (<= 1968 bits); a single bit of a holding register is its own masked write,
// since its neighbours in the word belong to the device. A batch never starts or ends with a
// filler, and one made of fillers only is not sent.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "drivers/modbus/settings.hpp"
#include "drivers/modbus/value_codec.hpp"

namespace pb::modbus {

struct WriteItem {
  std::size_t output = 0;            // the caller's index (into its output list)
  const ChannelSettings* channel = nullptr;
  RawValue value;
  bool filler = false;               // not due: rewritten with its confirmed value to close a gap
};

struct WriteBatch {
  int unit = 1;
  Table table = Table::holding;
  int address = 0;
  std::vector<std::uint16_t> words;  // registers, or 0/1 per coil
  std::optional<int> bit;            // masked write of one bit (words = {0 or 1})
  std::vector<WriteItem> items;      // what the batch carries, to confirm after it succeeds
};

// `fillers`: outputs that are not due, with the value the device has; bit outputs among them
// are ignored.
std::vector<WriteBatch> batch_writes(std::vector<WriteItem> items, std::vector<WriteItem> fillers = {},
                                     int max_registers = 123, int max_coils = 1968);

}  // namespace pb::modbus
