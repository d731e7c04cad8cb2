#include "drivers/modbus/modbus_link.hpp"

#include <modbus.h>

#include <cerrno>
#include <thread>

namespace pb::modbus {

ModbusLink::ModbusLink(const ModbusSettings& s) {
  if (const auto* t = std::get_if<TcpBus>(&s.bus)) {
    // _pi resolves host names too (plain modbus_new_tcp takes only dotted IPv4).
    ctx_ = modbus_new_tcp_pi(t->host.c_str(), std::to_string(t->port).c_str());
    description_ = describe(*t);
  } else {
    const auto& r = std::get<RtuBus>(s.bus);
    ctx_ = modbus_new_rtu(r.port.c_str(), r.baud, r.parity, r.data_bits, r.stop_bits);
    description_ = describe(r);
    tcp_ = false;
    rs485_ = r.rs485;
  }
  response_timeout_ = s.response_timeout;
  if (ctx_) {
    const auto us = std::chrono::duration_cast<std::chrono::microseconds>(s.response_timeout).count();
    modbus_set_response_timeout(ctx_, std::uint32_t(us / 1000000), std::uint32_t(us % 1000000));
    // A silence inside one frame longer than this means the frame is broken; libmodbus'
    // 0.5 s default would let one bad frame stall the bus far beyond the response timeout.
    const auto byte_us = std::min<long long>(us, 100000);
    modbus_set_byte_timeout(ctx_, 0, std::uint32_t(byte_us));
  }
}

ModbusLink::~ModbusLink() {
  close();
  if (ctx_) modbus_free(ctx_);
}

LinkResult ModbusLink::connect() {
  if (!ctx_) return {Outcome::disconnected, "libmodbus could not create a context for " + description_};
  if (connected_) return {};
  if (modbus_connect(ctx_) == -1) return {Outcome::disconnected, std::string("cannot open ") + description_ + ": " +
                                                                     modbus_strerror(errno)};
  if (rs485_ && modbus_rtu_set_serial_mode(ctx_, MODBUS_RTU_RS485) == -1) {
    const std::string why = modbus_strerror(errno);
    modbus_close(ctx_);
    return {Outcome::disconnected, description_ + ": the port does not accept RS-485 mode (" + why +
                                       "); set rs485: false for adapters that switch direction themselves"};
  }
  connected_ = true;
  return {};
}

void ModbusLink::close() {
  if (ctx_ && connected_) modbus_close(ctx_);
  connected_ = false;
}

LinkResult ModbusLink::fail(int err) {
  LinkResult r{Outcome::disconnected, modbus_strerror(err)};
  switch (err) {
    case ETIMEDOUT:
    case EMBXGPATH:  // a gateway says the unit behind it does not answer
    case EMBXGTAR:
    case EMBXSBUSY:
    case EMBXACK:
      r.outcome = Outcome::no_answer;
      break;
    case EMBBADDATA:
    case EMBBADSLAVE:
      // A late answer to an earlier, timed-out request (wrong transaction id or unit). The
      // answer to this request is still on its way: flushing at once would leave it to be
      // taken for the next request's answer, and every exchange after would be off by one.
      // So wait out the response time, then drop everything (libmodbus' "protocol recovery").
      std::this_thread::sleep_for(response_timeout_);
      modbus_flush(ctx_);
      r.outcome = Outcome::no_answer;
      break;
    case EMBBADCRC:
    case EMBBADEXC:
    case EMBUNKEXC:
    case EMBMDATA:
      // Line noise: drop the rest of the broken frame so the next exchange starts clean.
      modbus_flush(ctx_);
      r.outcome = Outcome::no_answer;
      break;
    case EMBXILFUN:
    case EMBXILADD:
    case EMBXILVAL:
    case EMBXSFAIL:
    case EMBXNACK:
    case EMBXMEMPAR:
      r.outcome = Outcome::exception;
      break;
    default:
      close();
      break;
  }
  if (r.outcome == Outcome::no_answer && err == ETIMEDOUT) {
    // A slow unit's late reply would otherwise be taken for the next request's answer.
    modbus_flush(ctx_);
  }
  return r;
}

LinkResult ModbusLink::read(int unit, Table table, int address, int count, std::vector<std::uint16_t>& out) {
  if (!connected_) return {Outcome::disconnected, "not connected"};
  modbus_set_slave(ctx_, unit);
  out.resize(std::size_t(count));
  int rc = -1;
  switch (table) {
    case Table::holding: rc = modbus_read_registers(ctx_, address, count, out.data()); break;
    case Table::input: rc = modbus_read_input_registers(ctx_, address, count, out.data()); break;
    case Table::coil:
    case Table::discrete:
      bits_.resize(std::size_t(count));
      rc = table == Table::coil ? modbus_read_bits(ctx_, address, count, bits_.data())
                                : modbus_read_input_bits(ctx_, address, count, bits_.data());
      for (int i = 0; rc != -1 && i < count; ++i) out[std::size_t(i)] = bits_[std::size_t(i)];
      break;
  }
  if (rc == -1) return fail(errno);
  return {};
}

LinkResult ModbusLink::write(const WriteBatch& b) {
  if (!connected_) return {Outcome::disconnected, "not connected"};
  modbus_set_slave(ctx_, b.unit);
  const int n = int(b.words.size());
  int rc = -1;
  if (b.table == Table::coil) {
    if (n == 1) {
      rc = modbus_write_bit(ctx_, b.address, b.words[0] ? 1 : 0);
    } else {
      bits_.resize(b.words.size());
      for (std::size_t i = 0; i < b.words.size(); ++i) bits_[i] = b.words[i] ? 1 : 0;
      rc = modbus_write_bits(ctx_, b.address, n, bits_.data());
    }
  } else if (b.bit) {
    const auto mask = std::uint16_t(1u << *b.bit);
    rc = modbus_mask_write_register(ctx_, b.address, std::uint16_t(~mask), b.words[0] ? mask : 0);
  } else if (n == 1) {
    rc = modbus_write_register(ctx_, b.address, b.words[0]);
  } else {
    rc = modbus_write_registers(ctx_, b.address, n, b.words.data());
  }
  if (rc == -1) return fail(errno);
  return {};
}

}  // namespace pb::modbus
