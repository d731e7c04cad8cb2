// libFuzzer: Modbus replies through the read planner and the value codec. The first bytes
// describe up to 16 input channels (unit, table, address, type, bit, word order, scale, rate)
// as a panel file could; the planner merges them into reads, every read is answered with
// registers taken from the rest of the input and decoded per channel, and every merged read is
// split as a refused one would be (exception 02) until each part holds one channel. Checked: a
// read stays inside the limits, spans each of its channels, a split keeps every channel exactly
// once, encode never crashes on what decode produced.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "byte_reader.hpp"
#include <vector>

#include "drivers/modbus/read_planner.hpp"
#include "drivers/modbus/value_codec.hpp"

namespace {

using namespace pb::modbus;


bool is_bits(Table t) { return t == Table::coil || t == Table::discrete; }

void check_read(const PlannedRead& r, const std::vector<ChannelSettings>& ch, const PlanLimits& lim) {
  if (r.count <= 0 || r.channels.empty()) __builtin_trap();
  if (r.count > (is_bits(r.table) ? lim.max_bits : lim.max_registers)) __builtin_trap();
  for (auto i : r.channels) {
    const auto& c = ch[i];
    if (c.unit != r.unit || c.table != r.table) __builtin_trap();
    if (c.address < r.start || c.address + span_of(c) > r.start + r.count) __builtin_trap();
  }
}

// Splits as the driver does for a refused read, down to single channels.
void split_down(const PlannedRead& r, const std::vector<ChannelSettings>& ch, const PlanLimits& lim, int depth) {
  check_read(r, ch, lim);
  if (r.channels.size() < 2 || depth > 40) return;
  auto [lo, hi] = split_read(r, ch);
  if (lo.channels.size() + hi.channels.size() != r.channels.size()) __builtin_trap();
  std::vector<std::size_t> both = lo.channels;
  both.insert(both.end(), hi.channels.begin(), hi.channels.end());
  std::sort(both.begin(), both.end());
  std::vector<std::size_t> orig = r.channels;
  std::sort(orig.begin(), orig.end());
  if (both != orig) __builtin_trap();
  split_down(lo, ch, lim, depth + 1);
  split_down(hi, ch, lim, depth + 1);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pb::fuzz::ByteReader in{{data, size}};
  PlanLimits lim;
  lim.max_registers = 4 + in.next() % 122;  // the settings refuse a limit below a channel's span (4 at most)
  lim.max_bits = 1 + (in.next() * 8) % 2000;
  lim.gap_registers = in.next() % 16;
  lim.gap_bits = in.next() % 128;
  std::vector<ChannelSettings> ch(1 + in.next() % 16);
  for (auto& c : ch) {
    const std::uint8_t a = in.next(), b = in.next(), f = in.next();
    c.unit = 1 + a % 3;
    c.table = static_cast<Table>((a >> 2) % 4);
    c.address = b + 256 * (f % 4);
    if (is_bits(c.table)) {
      c.type = ValueType::boolean;
    } else {
      c.type = static_cast<ValueType>(1 + (f >> 2) % 8);
      if (f & 0x80 && c.type == ValueType::u16) c.bit = a % 16;
    }
    c.word_order = static_cast<WordOrder>((a >> 4) % 4);
    c.scale = (f & 0x40) ? 0.1 : 1.0;
    c.offset = (a & 0x80) ? -40.0 : 0.0;
    c.poll_hz = (b & 1) ? 10.0 : 50.0;
  }
  std::vector<std::size_t> which;
  for (std::size_t i = 0; i < ch.size(); ++i) which.push_back(i);
  const auto reads = plan_reads(ch, which, lim);
  std::vector<int> covered(ch.size(), 0);
  std::vector<std::uint16_t> words;
  for (const auto& r : reads) {
    check_read(r, ch, lim);
    for (auto i : r.channels) ++covered[i];
    // The unit's answer: count registers (or bits as 0/1) from the input.
    words.assign(static_cast<std::size_t>(r.count), 0);
    for (auto& w : words) w = is_bits(r.table) ? in.next() & 1 : std::uint16_t(in.next() << 8 | in.next());
    for (auto i : r.channels) {
      const auto& c = ch[i];
      const double v = decode(c, std::span<const std::uint16_t>(words).subspan(std::size_t(c.address - r.start)));
      if (auto raw = encode(c, v)) {
        if (raw->count > 4) __builtin_trap();
      } else if (!std::isnan(v)) {
        __builtin_trap();  // only NaN has no words
      }
    }
    split_down(r, ch, lim, 0);
  }
  for (int n : covered)
    if (n != 1) __builtin_trap();  // every selected channel is read exactly once
  return 0;
}
