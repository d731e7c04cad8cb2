// parse_modbus_settings: the YAML schema of a Modbus device, declared once, here.
//
//   driver: modbus
//   tcp: {host: 127.0.0.1, port: 502}            # or
//   rtu: {port: /dev/ttyUSB0, baud: 19200, parity: E, data_bits: 8, stop_bits: 1, rs485: false}
//   response_timeout_ms: 200    retries: 1    offline_after: 3
//   backoff_initial_ms: 100     backoff_max_ms: 5000
//   merge_gap_registers: 8      merge_gap_bits: 64
//   max_read_registers: 125     max_read_bits: 2000
//   units: [{id: 1, name: relays}, ...]          # optional; when given, channels must use them
//   channels:
//     - {name: flaps, unit: 1, table: holding, address: 100, type: f32, word_order: CDAB,
//        scale: 0.1, offset: 0, poll_hz: 20, direction: input}
//     - {name: gear.lamp, table: coil, address: 3, direction: output, min_period_ms: 50}
//     - {name: door, table: input, address: 7, bit: 3}
#include <algorithm>

#include "config/yaml_reader.hpp"
#include "drivers/modbus/settings.hpp"
#include "core/diag/plural.hpp"

namespace pb::modbus {
namespace {

using config::MapReader;
using config::Need;

const std::vector<std::string> kTables = {"coil", "discrete", "input", "holding"};
const std::vector<std::string> kTypes = {"bool", "u16", "s16", "u32", "s32", "f32", "u64", "s64", "f64"};
const std::vector<std::string> kOrders = {"ABCD", "CDAB", "BADC", "DCBA"};

template <typename E>
E index_to_enum(const std::vector<std::string>& names, const std::string& s) {
  return static_cast<E>(std::find(names.begin(), names.end(), s) - names.begin());
}

std::string range_text(const ChannelSettings& c) {
  const int span = span_of(c);
  std::string s = "unit " + std::to_string(c.unit) + " " + to_string(c.table) + " " + std::to_string(c.address);
  if (span > 1) s += ".." + std::to_string(c.address + span - 1);
  if (c.bit) s += " bit " + std::to_string(*c.bit);
  return s;
}

bool overlaps(const ChannelSettings& a, const ChannelSettings& b) {
  if (a.unit != b.unit || a.table != b.table) return false;
  const int a_end = a.address + span_of(a), b_end = b.address + span_of(b);
  if (a.address >= b_end || b.address >= a_end) return false;
  // Distinct bits of one register are distinct channels (a status word read as flags).
  if (a.bit && b.bit && a.address == b.address && *a.bit != *b.bit) return false;
  return true;
}

void read_bus(MapReader& r, ModbusSettings& s) {
  r.allow({"tcp", "rtu"});
  const bool tcp = r.has("tcp"), rtu = r.has("rtu");
  if (tcp == rtu) {
    r.diags().error(r.where(), r.path() + ": needs exactly one bus, 'tcp: {host, port}' or 'rtu: {port, baud, "
                                          "parity, data_bits, stop_bits, rs485}'" +
                                   std::string(tcp ? ", got both" : ", got neither"));
  }
  if (tcp) {
    auto t = r.map("tcp");
    TcpBus b;
    if (auto v = t.string("host", Need::required)) b.host = *v;
    if (auto v = t.integer("port", Need::optional, 1, 65535)) b.port = int(*v);
    t.finish();
    s.bus = b;
  } else if (rtu) {
    auto t = r.map("rtu");
    RtuBus b;
    if (auto v = t.string("port", Need::required)) b.port = *v;
    if (auto v = t.integer("baud", Need::optional, 50, 4000000)) b.baud = int(*v);
    if (auto v = t.choice("parity", {"N", "E", "O"})) b.parity = (*v)[0];
    if (auto v = t.integer("data_bits", Need::optional, 5, 8)) b.data_bits = int(*v);
    if (auto v = t.integer("stop_bits", Need::optional, 1, 2)) b.stop_bits = int(*v);
    if (auto v = t.boolean("rs485")) b.rs485 = *v;
    t.finish();
    s.bus = b;
  }
}

void read_timing(MapReader& r, ModbusSettings& s) {
  using ms = std::chrono::milliseconds;
  if (auto v = r.integer("response_timeout_ms", Need::optional, 1, 60000)) s.response_timeout = ms(*v);
  if (auto v = r.integer("retries", Need::optional, 0, 10)) s.retries = int(*v);
  if (auto v = r.integer("offline_after", Need::optional, 1, 1000)) s.offline_after = int(*v);
  if (auto v = r.integer("backoff_initial_ms", Need::optional, 1, 600000)) s.backoff_initial = ms(*v);
  if (auto v = r.integer("backoff_max_ms", Need::optional, 1, 3600000)) s.backoff_max = ms(*v);
  if (s.backoff_max < s.backoff_initial)
    r.error("backoff_max_ms", std::to_string(s.backoff_max.count()) + " is below backoff_initial_ms (" +
                                  std::to_string(s.backoff_initial.count()) + "); valid: " +
                                  std::to_string(s.backoff_initial.count()) + " or more");
  if (auto v = r.integer("max_read_registers", Need::optional, 1, 125)) s.max_read_registers = int(*v);
  if (auto v = r.integer("max_read_bits", Need::optional, 1, 2000)) s.max_read_bits = int(*v);
  if (auto v = r.integer("merge_gap_registers", Need::optional, 0, 124)) s.merge_gap_registers = int(*v);
  if (auto v = r.integer("merge_gap_bits", Need::optional, 0, 1999)) s.merge_gap_bits = int(*v);
}

std::pair<long long, long long> unit_range(const ModbusSettings& s) {
  // RTU: 0 is broadcast (no replies), 248..255 are reserved. TCP: the unit id only routes
  // through gateways, so any byte is valid.
  return std::holds_alternative<RtuBus>(s.bus) ? std::pair{1LL, 247LL} : std::pair{0LL, 255LL};
}

void read_units(MapReader& r, ModbusSettings& s) {
  auto list = r.node("units");
  if (!list.IsDefined() || list.IsNull()) return;
  if (!list.IsSequence()) {
    r.error("units", "expected a list like [{id: 1, name: relays}]");
    return;
  }
  const auto [lo, hi] = unit_range(s);
  for (std::size_t i = 0; i < list.size(); ++i) {
    MapReader u(list[i], r.file(), r.diags(), r.key_path("units") + "[" + std::to_string(i) + "]");
    UnitSettings unit;
    auto id = u.integer("id", Need::required, lo, hi);
    if (auto v = u.string("name")) unit.name = *v;
    u.finish();
    if (!id) continue;
    unit.id = int(*id);
    if (std::any_of(s.units.begin(), s.units.end(), [&](const UnitSettings& x) { return x.id == unit.id; }))
      u.error("id", "unit " + std::to_string(unit.id) + " is declared twice");
    else
      s.units.push_back(unit);
  }
}

std::string declared_units(const ModbusSettings& s) {
  std::string out;
  for (const auto& u : s.units) out += (out.empty() ? "" : ", ") + std::to_string(u.id);
  return out;
}

// One channel; false when it is unusable (already reported).
bool read_channel(MapReader& c, const ModbusSettings& s, bool units_declared, ChannelSettings& ch) {
  const auto errors = c.diags().error_count();
  if (auto v = c.string("name", Need::required)) ch.name = *v;
  const auto [lo, hi] = unit_range(s);
  if (units_declared && s.units.size() == 1) ch.unit = s.units.front().id;
  if (auto v = c.integer("unit", Need::optional, lo, hi)) {
    ch.unit = int(*v);
    if (units_declared && std::none_of(s.units.begin(), s.units.end(),
                                       [&](const UnitSettings& u) { return u.id == ch.unit; }))
      c.error("unit", "unit " + std::to_string(ch.unit) + " is not declared in units; declared: " + declared_units(s));
  }
  auto table = c.choice("table", kTables, Need::required);
  if (table) ch.table = index_to_enum<Table>(kTables, *table);
  auto address = c.integer("address", Need::required, 0, 65535);
  if (address) ch.address = int(*address);
  if (auto v = c.integer("bit", Need::optional, 0, 15)) {
    if (table && is_bit_table(ch.table))
      c.error("bit", "a " + *table + " channel is already a single bit; 'bit' applies to input and holding registers");
    else
      ch.bit = int(*v);
  }
  const bool single_bit = is_bit_table(ch.table) || ch.bit;
  ch.type = single_bit ? ValueType::boolean : ValueType::u16;
  if (auto v = c.choice("type", kTypes)) {
    const auto t = index_to_enum<ValueType>(kTypes, *v);
    if (single_bit && t != ValueType::boolean)
      c.error("type", "a single bit (" + std::string(ch.bit ? "bit of a register" : to_string(ch.table)) +
                          ") has type bool, got " + *v);
    else if (!single_bit && t == ValueType::boolean)
      c.error("type", "bool on a " + std::string(to_string(ch.table)) + " register needs 'bit: 0..15'; or use " +
                          "u16, s16, u32, s32, f32, u64, s64, f64");
    else
      ch.type = t;
  }
  if (auto v = c.choice("word_order", kOrders)) ch.word_order = index_to_enum<WordOrder>(kOrders, *v);
  if (auto v = c.number("scale")) {
    if (*v == 0.0) c.error("scale", "0 would make every value 0; valid: any other number");
    else ch.scale = *v;
  }
  if (auto v = c.number("offset")) ch.offset = *v;
  if (auto v = c.choice("direction", {"input", "output"}))
    ch.direction = *v == "output" ? drivers::Direction::output : drivers::Direction::input;
  const bool output = ch.direction == drivers::Direction::output;
  if (output && table && (ch.table == Table::input || ch.table == Table::discrete))
    c.error("direction", "the " + *table + " table is read-only; outputs use holding or coil");
  if (c.has("poll_hz") && output) c.error("poll_hz", "outputs are written, not polled; remove poll_hz");
  if (auto v = c.number("poll_hz", Need::optional, 0.001, 100000)) ch.poll_hz = *v;
  if (c.has("min_period_ms") && !output) c.error("min_period_ms", "applies to outputs only");
  if (auto v = c.integer("min_period_ms", Need::optional, 0, 3600000)) ch.min_period = std::chrono::milliseconds(*v);
  c.finish();
  if (address && ch.address + span_of(ch) - 1 > 65535) {
    c.error("address", "a " + std::string(to_string(ch.type)) + " needs " + count_of(span_of(ch), "register") +
                           ", " + std::to_string(ch.address) + ".." +
                           std::to_string(ch.address + span_of(ch) - 1) + " ends past 65535; valid: 0.." +
                           std::to_string(65536 - span_of(ch)));
  }
  if (!is_bit_table(ch.table) && span_of(ch) > s.max_read_registers)
    c.error("type", std::string("a ") + to_string(ch.type) + " needs " + count_of(span_of(ch), "register") +
                        " in one read, but max_read_registers is " + std::to_string(s.max_read_registers) +
                        "; valid: a type of at most that many registers");
  return c.diags().error_count() == errors;
}

void read_channels(MapReader& r, ModbusSettings& s) {
  const bool units_declared = !s.units.empty();
  auto list = r.node("channels", Need::required);
  if (!list.IsDefined() || list.IsNull()) return;
  if (!list.IsSequence() || list.size() == 0) {
    r.error("channels", "expected a non-empty list like [{name: flaps, table: holding, address: 100}]");
    return;
  }
  std::vector<std::pair<std::string, SourcePos>> where;  // path and address position
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = r.key_path("channels") + "[" + std::to_string(i) + "]";
    MapReader c(list[i], r.file(), r.diags(), path);
    ChannelSettings ch;
    if (!read_channel(c, s, units_declared, ch)) continue;
    for (std::size_t j = 0; j < s.channels.size(); ++j) {
      const auto& other = s.channels[j];
      if (other.name == ch.name) {
        c.error("name", "'" + ch.name + "' is already the name of " + where[j].first + " at " +
                            std::to_string(where[j].second.line) + ":" + std::to_string(where[j].second.column));
      } else if (overlaps(other, ch)) {
        c.error("address", "'" + ch.name + "' (" + range_text(ch) + ") overlaps " + where[j].first + " '" +
                               other.name + "' (" + range_text(other) + ")");
      }
    }
    where.emplace_back(path, c.where("address"));
    s.channels.push_back(std::move(ch));
  }
}

}  // namespace

std::optional<ModbusSettings> parse_modbus_settings(config::MapReader& r) {
  r.allow({"driver", "name"});
  const auto errors = r.diags().error_count();
  ModbusSettings s;
  read_bus(r, s);
  read_timing(r, s);
  read_units(r, s);
  read_channels(r, s);
  r.finish();
  if (r.diags().error_count() != errors) return std::nullopt;
  // Units a channel names without a `units:` list exist implicitly, so per-unit state covers them.
  for (const auto& c : s.channels)
    if (std::none_of(s.units.begin(), s.units.end(), [&](const UnitSettings& u) { return u.id == c.unit; }))
      s.units.push_back({c.unit, ""});
  std::sort(s.units.begin(), s.units.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return s;
}

}  // namespace pb::modbus
