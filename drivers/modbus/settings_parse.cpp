// parse_modbus_settings: the YAML schema of a Modbus device, declared once, here.
//
//   driver: modbus
//   tcp: {host: 127.0.0.1, port: 502}            # or
//   rtu: {port: /dev/ttyUSB0, baud: 19200, parity: E, data_bits: 8, stop_bits: 1, rs485: false}
//   response_timeout_ms: 200    retries: 1    offline_after: 3
//   reconnect: { first_ms: 100, max_ms: 5000 }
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
#include "config/reconnect_setting.hpp"
#include "drivers/modbus/settings.hpp"
#include "core/diag/plural.hpp"

namespace pb::modbus {
namespace {

using config::KeyType;
using config::MapReader;
using config::Need;

const std::vector<std::string> kTables = {"coil", "discrete", "input", "holding"};
const std::vector<std::string> kTypes = {"bool", "u16", "s16", "u32", "s32", "f32", "u64", "s64", "f64"};
const std::vector<std::string> kOrders = {"ABCD", "CDAB", "BADC", "DCBA"};

const config::KeyTable& tcp_keys() {
  static const config::KeyTable t{
      .id = "modbus_tcp",
      .doc = "Modbus TCP",
      .keys = {
          {.name = "host", .type = KeyType::string, .doc = "the server's address or name", .required = true},
          {.name = "port", .type = KeyType::integer, .doc = "TCP port", .min = 1, .max = 65535, .default_text = "502"},
      }};
  return t;
}

const config::KeyTable& rtu_keys() {
  static const config::KeyTable t{
      .id = "modbus_rtu",
      .doc = "Modbus RTU on a serial line",
      .keys = {
          {.name = "port", .type = KeyType::string, .doc = "the serial port, e.g. /dev/serial/by-id/usb-FTDI_...",
           .required = true},
          {.name = "baud", .type = KeyType::integer, .doc = "bits per second", .min = 50, .max = 4000000,
           .default_text = "19200"},
          {.name = "parity", .type = KeyType::choice, .doc = "N none, E even, O odd", .options = {"N", "E", "O"},
           .default_text = "E"},
          {.name = "data_bits", .type = KeyType::integer, .doc = "data bits per character", .min = 5, .max = 8,
           .default_text = "8"},
          {.name = "stop_bits", .type = KeyType::integer, .doc = "stop bits", .min = 1, .max = 2, .default_text = "1"},
          {.name = "rs485", .type = KeyType::boolean, .doc = "switch the port to RS-485 mode (TIOCSRS485)",
           .default_text = "false"},
      }};
  return t;
}

const config::KeyTable& unit_keys() {
  static const config::KeyTable t{
      .id = "modbus_unit",
      .doc = "a unit (slave) on the bus",
      .keys = {
          {.name = "id", .type = KeyType::integer, .doc = "unit id: 1..247 on RTU, 0..255 on TCP", .min = 0, .max = 255,
           .required = true},
          {.name = "name", .type = KeyType::string, .doc = "a name for messages (default: unit ID)"},
      }};
  return t;
}

const config::KeyTable& channel_keys() {
  static const config::KeyTable t{
      .id = "modbus_channel",
      .doc = "a coil, discrete input or register (or registers) as a channel",
      .keys = {
          {.name = "name", .type = KeyType::string, .doc = "the channel's name (DEVICE/NAME in inputs and outputs)",
           .required = true},
          {.name = "unit", .type = KeyType::integer, .doc = "unit id (the only declared unit, else 1)", .min = 0,
           .max = 255},
          {.name = "table", .type = KeyType::choice,
           .doc = "coil (bit, read-write), discrete (bit, read-only), input (register, read-only), holding (register)",
           .options = {"coil", "discrete", "input", "holding"}, .required = true},
          {.name = "address", .type = KeyType::integer, .doc = "0-based protocol address", .min = 0, .max = 65535,
           .required = true},
          {.name = "bit", .type = KeyType::integer, .doc = "a register's bit 0..15 as a channel of its own", .min = 0,
           .max = 15},
          {.name = "type", .type = KeyType::choice, .doc = "the value's type (32- and 64-bit types span 2 or 4 registers)",
           .options = {"bool", "u16", "s16", "u32", "s32", "f32", "u64", "s64", "f64"}, .default_text = "u16 (bool for bits)"},
          {.name = "word_order", .type = KeyType::choice,
           .doc = "byte order of multi-register values, most significant first (ABCD: Modbus big-endian)",
           .options = {"ABCD", "CDAB", "BADC", "DCBA"}, .default_text = "ABCD"},
          {.name = "scale", .type = KeyType::number, .doc = "value = raw x scale + offset (not 0)", .default_text = "1"},
          {.name = "offset", .type = KeyType::number, .doc = "value = raw x scale + offset", .default_text = "0"},
          {.name = "direction", .type = KeyType::choice, .doc = "input (polled) or output (written)",
           .options = {"input", "output"}, .default_text = "input"},
          {.name = "poll_hz", .type = KeyType::number, .doc = "inputs: polls per second", .min = 0.001, .max = 100000,
           .default_text = "10"},
          {.name = "min_period_ms", .type = KeyType::integer, .doc = "outputs: at most one write per period", .min = 0,
           .max = 3600000, .default_text = "0"},
      }};
  return t;
}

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
  const bool tcp = r.has("tcp"), rtu = r.has("rtu");
  if (tcp == rtu) {
    r.diags().error(r.where(), r.path() + ": needs exactly one bus, 'tcp: {host, port}' or 'rtu: {port, baud, "
                                          "parity, data_bits, stop_bits, rs485}'" +
                                   std::string(tcp ? ", got both" : ", got neither"));
  }
  if (tcp) {
    auto t = r.map("tcp");
    TcpBus b;
    if (auto v = t.string("host")) b.host = *v;
    if (auto v = t.integer("port")) b.port = int(*v);
    t.finish();
    s.bus = b;
  } else if (rtu) {
    auto t = r.map("rtu");
    RtuBus b;
    if (auto v = t.string("port")) b.port = *v;
    if (auto v = t.integer("baud")) b.baud = int(*v);
    if (auto v = t.choice("parity")) b.parity = (*v)[0];
    if (auto v = t.integer("data_bits")) b.data_bits = int(*v);
    if (auto v = t.integer("stop_bits")) b.stop_bits = int(*v);
    if (auto v = t.boolean("rs485")) b.rs485 = *v;
    t.finish();
    s.bus = b;
  }
}

void read_timing(MapReader& r, ModbusSettings& s) {
  using ms = std::chrono::milliseconds;
  if (auto v = r.integer("response_timeout_ms")) s.response_timeout = ms(*v);
  if (auto v = r.integer("retries")) s.retries = int(*v);
  if (auto v = r.integer("offline_after")) s.offline_after = int(*v);
  // The family's earlier names for what every family now calls reconnect: still read, with
  // a warning that gives the new form.
  if (r.has("backoff_initial_ms") || r.has("backoff_max_ms")) {
    auto old = s.reconnect;
    if (auto v = r.integer("backoff_initial_ms")) old.first = ms(*v);
    if (auto v = r.integer("backoff_max_ms")) old.max = ms(*v);
    const char* key = r.has("backoff_initial_ms") ? "backoff_initial_ms" : "backoff_max_ms";
    r.warning(key, "backoff_initial_ms and backoff_max_ms are the old form; write reconnect: { first_ms: " +
                       std::to_string(old.first.count()) + ", max_ms: " + std::to_string(old.max.count()) + " }");
    if (old.max < old.first)
      r.error(key, "backoff_max_ms " + std::to_string(old.max.count()) + " is below backoff_initial_ms " +
                       std::to_string(old.first.count()) + "; valid: " + std::to_string(old.first.count()) + " or more");
    else
      s.reconnect = old;
  }
  config::read_reconnect(r, s.reconnect);
  if (auto v = r.integer("max_read_registers")) s.max_read_registers = int(*v);
  if (auto v = r.integer("max_read_bits")) s.max_read_bits = int(*v);
  if (auto v = r.integer("merge_gap_registers")) s.merge_gap_registers = int(*v);
  if (auto v = r.integer("merge_gap_bits")) s.merge_gap_bits = int(*v);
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
    MapReader u(list[i], r.file(), r.diags(), r.key_path("units") + "[" + std::to_string(i) + "]", &unit_keys());
    UnitSettings unit;
    auto id = u.integer("id", Need::required, lo, hi);  // the range depends on the bus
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
  if (auto v = c.string("name")) ch.name = *v;
  const auto [lo, hi] = unit_range(s);
  if (units_declared && s.units.size() == 1) ch.unit = s.units.front().id;
  if (auto v = c.integer("unit", Need::optional, lo, hi)) {
    ch.unit = int(*v);
    if (units_declared && std::none_of(s.units.begin(), s.units.end(),
                                       [&](const UnitSettings& u) { return u.id == ch.unit; }))
      c.error("unit", "unit " + std::to_string(ch.unit) + " is not declared in units; declared: " + declared_units(s));
  }
  auto table = c.choice("table");
  if (table) ch.table = index_to_enum<Table>(kTables, *table);
  auto address = c.integer("address");
  if (address) ch.address = int(*address);
  if (auto v = c.integer("bit")) {
    if (table && is_bit_table(ch.table))
      c.error("bit", "a " + *table + " channel is already a single bit; 'bit' applies to input and holding registers");
    else
      ch.bit = int(*v);
  }
  const bool single_bit = is_bit_table(ch.table) || ch.bit;
  ch.type = single_bit ? ValueType::boolean : ValueType::u16;
  if (auto v = c.choice("type")) {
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
  if (auto v = c.choice("word_order")) ch.word_order = index_to_enum<WordOrder>(kOrders, *v);
  if (auto v = c.number("scale")) {
    if (*v == 0.0) c.error("scale", "0 would make every value 0; valid: any other number");
    else ch.scale = *v;
  }
  if (auto v = c.number("offset")) ch.offset = *v;
  if (auto v = c.choice("direction"))
    ch.direction = *v == "output" ? drivers::Direction::output : drivers::Direction::input;
  const bool output = ch.direction == drivers::Direction::output;
  if (output && table && (ch.table == Table::input || ch.table == Table::discrete))
    c.error("direction", "the " + *table + " table is read-only; outputs use holding or coil");
  if (c.has("poll_hz") && output) c.error("poll_hz", "outputs are written, not polled; remove poll_hz");
  if (auto v = c.number("poll_hz")) ch.poll_hz = *v;
  if (c.has("min_period_ms") && !output) c.error("min_period_ms", "applies to outputs only");
  if (auto v = c.integer("min_period_ms")) ch.min_period = std::chrono::milliseconds(*v);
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
  auto list = r.node("channels");
  if (!list.IsDefined() || list.IsNull()) return;
  if (!list.IsSequence() || list.size() == 0) {
    r.error("channels", "expected a non-empty list like [{name: flaps, table: holding, address: 100}]");
    return;
  }
  std::vector<std::pair<std::string, SourcePos>> where;  // path and address position
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = r.key_path("channels") + "[" + std::to_string(i) + "]";
    MapReader c(list[i], r.file(), r.diags(), path, &channel_keys());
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

const config::KeyTable& modbus_keys() {
  static const config::KeyTable t{
      .id = "modbus_device",
      .family = "modbus",
      .doc = "Modbus RTU or TCP I/O modules (libmodbus, one worker thread per bus)",
      .keys = {
          {.name = "tcp", .type = KeyType::table, .doc = "the bus is Modbus TCP: { host, port }", .sub = &tcp_keys()},
          {.name = "rtu", .type = KeyType::table,
           .doc = "the bus is a serial line: { port, baud, parity, data_bits, stop_bits, rs485 }", .sub = &rtu_keys()},
          {.name = "response_timeout_ms", .type = KeyType::integer, .doc = "how long to wait for an answer", .min = 1,
           .max = 60000, .default_text = "200"},
          {.name = "retries", .type = KeyType::integer, .doc = "extra attempts for a unit that is online", .min = 0,
           .max = 10, .default_text = "1"},
          {.name = "offline_after", .type = KeyType::integer,
           .doc = "consecutive failed exchanges before a unit is offline", .min = 1, .max = 1000, .default_text = "3"},
          config::reconnect_key(),
          config::reconnect_ms_key(),
          {.name = "backoff_initial_ms", .type = KeyType::integer,
           .doc = "deprecated: reconnect: { first_ms } (the first retry delay of an offline unit)", .min = 1,
           .max = 600000},
          {.name = "backoff_max_ms", .type = KeyType::integer,
           .doc = "deprecated: reconnect: { max_ms } (the longest retry delay of an offline unit)", .min = 1,
           .max = 3600000},
          {.name = "max_read_registers", .type = KeyType::integer,
           .doc = "registers per read (the protocol's limit; some devices take fewer)", .min = 1, .max = 125,
           .default_text = "125"},
          {.name = "max_read_bits", .type = KeyType::integer, .doc = "coils or discrete inputs per read", .min = 1,
           .max = 2000, .default_text = "2000"},
          {.name = "merge_gap_registers", .type = KeyType::integer, .doc = "unused registers one merged read may span",
           .min = 0, .max = 124, .default_text = "8"},
          {.name = "merge_gap_bits", .type = KeyType::integer, .doc = "unused bits one merged read may span", .min = 0,
           .max = 1999, .default_text = "64"},
          {.name = "units", .type = KeyType::table_list,
           .doc = "the units on the bus: [{ id, name }]; when given, channels must use them", .sub = &unit_keys()},
          {.name = "channels", .type = KeyType::table_list, .doc = "the device's channels (at least one)",
           .required = true, .sub = &channel_keys()},
      },
      .extra_schema = R"j({"oneOf": [{"required": ["tcp"]}, {"required": ["rtu"]}]})j"};
  return t;
}

std::optional<ModbusSettings> parse_modbus_settings(config::MapReader& r) {
  r.use_table(modbus_keys());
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
