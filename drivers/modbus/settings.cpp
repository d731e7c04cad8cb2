#include "drivers/modbus/settings.hpp"

#include <cstdio>

namespace pb::modbus {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

const char* to_string(Table t) {
  switch (t) {
    case Table::coil: return "coil";
    case Table::discrete: return "discrete";
    case Table::input: return "input";
    case Table::holding: return "holding";
  }
  return "?";
}

const char* to_string(ValueType t) {
  switch (t) {
    case ValueType::boolean: return "bool";
    case ValueType::u16: return "u16";
    case ValueType::s16: return "s16";
    case ValueType::u32: return "u32";
    case ValueType::s32: return "s32";
    case ValueType::f32: return "f32";
    case ValueType::u64: return "u64";
    case ValueType::s64: return "s64";
    case ValueType::f64: return "f64";
  }
  return "?";
}

const char* to_string(WordOrder o) {
  switch (o) {
    case WordOrder::ABCD: return "ABCD";
    case WordOrder::CDAB: return "CDAB";
    case WordOrder::BADC: return "BADC";
    case WordOrder::DCBA: return "DCBA";
  }
  return "?";
}

bool is_bit_table(Table t) { return t == Table::coil || t == Table::discrete; }

int words_of(ValueType t) {
  switch (t) {
    case ValueType::u32:
    case ValueType::s32:
    case ValueType::f32: return 2;
    case ValueType::u64:
    case ValueType::s64:
    case ValueType::f64: return 4;
    default: return 1;
  }
}

int span_of(const ChannelSettings& c) { return is_bit_table(c.table) || c.bit ? 1 : words_of(c.type); }

std::string describe(const ChannelSettings& c) {
  std::string s = "unit " + std::to_string(c.unit) + " " + to_string(c.table) + " " + std::to_string(c.address);
  if (c.bit) return s + " bit " + std::to_string(*c.bit);
  if (is_bit_table(c.table)) return s;
  s += std::string(" ") + to_string(c.type);
  if (span_of(c) > 1 || c.word_order != WordOrder::ABCD) s += std::string(" ") + to_string(c.word_order);
  if (c.scale != 1.0) s += " x" + number(c.scale);
  if (c.offset != 0.0) s += (c.offset > 0 ? " +" : " ") + number(c.offset);
  return s;
}

std::string describe(const TcpBus& b) { return "tcp " + b.host + ":" + std::to_string(b.port); }

std::string describe(const RtuBus& b) {
  return "rtu " + b.port + " " + std::to_string(b.baud) + " " + std::to_string(b.data_bits) + b.parity +
         std::to_string(b.stop_bits) + (b.rs485 ? " rs485" : "");
}

std::string unit_name(const ModbusSettings& s, int unit) {
  for (const auto& u : s.units)
    if (u.id == unit && !u.name.empty()) return "unit " + std::to_string(unit) + " (" + u.name + ")";
  return "unit " + std::to_string(unit);
}

}  // namespace pb::modbus
