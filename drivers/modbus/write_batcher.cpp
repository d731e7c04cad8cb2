#include "drivers/modbus/write_batcher.hpp"

#include <algorithm>
#include <tuple>

namespace pb::modbus {

std::vector<WriteBatch> batch_writes(std::vector<WriteItem> items, int max_registers, int max_coils) {
  std::sort(items.begin(), items.end(), [](const WriteItem& a, const WriteItem& b) {
    return std::tuple(a.channel->unit, int(a.channel->table), a.channel->address) <
           std::tuple(b.channel->unit, int(b.channel->table), b.channel->address);
  });
  std::vector<WriteBatch> out;
  for (auto& it : items) {
    const auto& c = *it.channel;
    if (!c.bit && !out.empty()) {
      auto& b = out.back();
      const int limit = c.table == Table::coil ? max_coils : max_registers;
      const bool adjacent = !b.bit && b.unit == c.unit && b.table == c.table &&
                            b.address + int(b.words.size()) == c.address;
      if (adjacent && int(b.words.size()) + it.value.count <= limit) {
        b.words.insert(b.words.end(), it.value.words.begin(), it.value.words.begin() + it.value.count);
        b.items.push_back(it);
        continue;
      }
    }
    WriteBatch b;
    b.unit = c.unit;
    b.table = c.table;
    b.address = c.address;
    b.bit = c.bit;
    b.words.assign(it.value.words.begin(), it.value.words.begin() + it.value.count);
    b.items.push_back(it);
    out.push_back(std::move(b));
  }
  return out;
}

}  // namespace pb::modbus
