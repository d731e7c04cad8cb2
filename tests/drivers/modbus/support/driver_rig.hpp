#pragma once
// Building blocks for the driver tests: settings for a bus, channels, and binding that fails
// the test with the driver's own message.
#include <gtest/gtest.h>

#include <chrono>
#include <variant>

#include "drivers/modbus/modbus_driver.hpp"

namespace pb::modbus::testing {

using namespace std::chrono_literals;

inline ModbusSettings fast_settings(std::variant<TcpBus, RtuBus> bus) {
  ModbusSettings s;
  s.bus = std::move(bus);
  s.response_timeout = 200ms;
  s.reconnect.first = 20ms;
  s.reconnect.max = 200ms;
  return s;
}

inline ChannelSettings input(std::string name, int unit, Table t, int address, ValueType type = ValueType::u16,
                             WordOrder order = WordOrder::ABCD, double hz = 100) {
  ChannelSettings c;
  c.name = std::move(name);
  c.unit = unit;
  c.table = t;
  c.address = address;
  c.type = is_bit_table(t) ? ValueType::boolean : type;
  c.word_order = order;
  c.poll_hz = hz;
  return c;
}

inline ChannelSettings output(std::string name, int unit, Table t, int address, ValueType type = ValueType::u16,
                              std::chrono::milliseconds min_period = 0ms) {
  auto c = input(std::move(name), unit, t, address, type);
  c.direction = drivers::Direction::output;
  c.min_period = min_period;
  return c;
}

// Adds the units the channels name (what parse_modbus_settings does).
inline ModbusSettings with_units(ModbusSettings s) {
  for (const auto& c : s.channels) {
    bool known = false;
    for (const auto& u : s.units) known |= u.id == c.unit;
    if (!known) s.units.push_back({c.unit, ""});
  }
  return s;
}

inline drivers::ChannelId bound(const drivers::BindResult& r) {
  if (const auto* e = std::get_if<std::string>(&r)) ADD_FAILURE() << *e;
  return std::holds_alternative<drivers::ChannelId>(r) ? std::get<drivers::ChannelId>(r) : 0;
}


inline drivers::DeviceState unit_state(const ModbusDriver& d, int id) {
  for (const auto& u : d.units())
    if (u.id == id) return u.state;
  return drivers::DeviceState::offline;
}

}  // namespace pb::modbus::testing
