#include "drivers/modbus/write_batcher.hpp"

#include <algorithm>
#include <tuple>

namespace pb::modbus {

namespace {

bool adjacent(const WriteItem& a, const WriteItem& b) {
  const auto& x = *a.channel;
  const auto& y = *b.channel;
  return !x.bit && !y.bit && x.unit == y.unit && x.table == y.table && x.address + a.value.count == y.address;
}

WriteBatch start_batch(const WriteItem& it) {
  const auto& c = *it.channel;
  WriteBatch b;
  b.unit = c.unit;
  b.table = c.table;
  b.address = c.address;
  b.bit = c.bit;
  return b;
}

void append(WriteBatch& b, const WriteItem& it) {
  b.words.insert(b.words.end(), it.value.words.begin(), it.value.words.begin() + it.value.count);
  b.items.push_back(it);
}

// One run of exactly adjacent items: cut into batches within `limit` words, none starting or
// ending with a filler.
void cut_run(const std::vector<WriteItem>& run, int limit, std::vector<WriteBatch>& out) {
  std::size_t i = 0;
  while (i < run.size()) {
    while (i < run.size() && run[i].filler) ++i;  // never start with a filler
    if (i == run.size()) return;
    WriteBatch b = start_batch(run[i]);
    std::size_t last_due = i;
    std::size_t j = i;
    int words = 0;
    for (; j < run.size() && words + run[j].value.count <= limit; ++j) {
      words += run[j].value.count;
      if (!run[j].filler) last_due = j;
    }
    for (std::size_t k = i; k <= last_due; ++k) append(b, run[k]);
    out.push_back(std::move(b));
    i = last_due + 1;
  }
}

}  // namespace

std::vector<WriteBatch> batch_writes(std::vector<WriteItem> items, std::vector<WriteItem> fillers, int max_registers,
                                     int max_coils) {
  for (auto& f : fillers)
    if (!f.channel->bit) {
      f.filler = true;
      items.push_back(f);
    }
  std::sort(items.begin(), items.end(), [](const WriteItem& a, const WriteItem& b) {
    return std::tuple(a.channel->unit, int(a.channel->table), a.channel->address, a.filler) <
           std::tuple(b.channel->unit, int(b.channel->table), b.channel->address, b.filler);
  });
  std::vector<WriteBatch> out;
  std::vector<WriteItem> run;
  auto close_run = [&] {
    if (run.empty()) return;
    const int limit = run.front().channel->table == Table::coil ? max_coils : max_registers;
    cut_run(run, limit, out);
    run.clear();
  };
  for (const auto& it : items) {
    if (it.channel->bit) {  // a masked write of its own
      close_run();
      if (it.filler) continue;
      WriteBatch b = start_batch(it);
      append(b, it);
      out.push_back(std::move(b));
      continue;
    }
    if (!run.empty() && !adjacent(run.back(), it)) close_run();
    run.push_back(it);
  }
  close_run();
  return out;
}

}  // namespace pb::modbus
