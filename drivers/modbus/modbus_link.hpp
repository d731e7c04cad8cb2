#pragma once
// The thin libmodbus part: one context (a TCP connection or a serial port), blocking calls,
// every failure sorted into what the caller must do about it. Used by one thread only.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/modbus/settings.hpp"
#include "drivers/modbus/write_batcher.hpp"

struct _modbus;

namespace pb::modbus {

enum class Outcome : std::uint8_t {
  ok,
  no_answer,     // timeout, CRC error, garbled or foreign frame: the unit's fault (or the line's)
  exception,     // the unit answered with an exception code: alive, refusing this request
  disconnected,  // the connection or port is gone: reconnect
};

struct LinkResult {
  Outcome outcome = Outcome::ok;
  std::string message;  // libmodbus' text for the errno, empty when ok
};

class ModbusLink {
 public:
  explicit ModbusLink(const ModbusSettings& s);
  ~ModbusLink();
  ModbusLink(const ModbusLink&) = delete;
  ModbusLink& operator=(const ModbusLink&) = delete;

  // Opens the connection or port; on failure the message says what and why.
  LinkResult connect();
  void close();
  bool connected() const { return connected_; }
  const std::string& description() const { return description_; }

  // `out` receives `count` registers, or one 0/1 word per bit for coil/discrete.
  LinkResult read(int unit, Table table, int address, int count, std::vector<std::uint16_t>& out);
  LinkResult write(const WriteBatch& batch);

 private:
  LinkResult fail(int err);

  _modbus* ctx_ = nullptr;
  bool connected_ = false;
  bool tcp_ = true;
  bool rs485_ = false;
  std::chrono::milliseconds response_timeout_{};
  std::string description_;
  std::vector<std::uint8_t> bits_;
};

}  // namespace pb::modbus
