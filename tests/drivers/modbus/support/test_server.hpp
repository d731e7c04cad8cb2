#pragma once
// A real Modbus peer for tests and the benchmark: libmodbus' own server (modbus_receive +
// modbus_reply over a modbus_mapping_t) on a thread, over TCP on 127.0.0.1 or RTU on a pty.
// It counts requests by function code, and can be told to stay silent for a unit, to answer
// slowly, to refuse addresses (exception 02, as a unit without them does), or to send a reply
// with a broken CRC (RTU), so tests can fault a real exchange. It keeps every write request it
// answered (time, function, address, values): what a peer received, for the output checker.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "drivers/modbus/settings.hpp"

struct _modbus;
struct _modbus_mapping_t;

namespace pb::modbus::testing {

class TestServer {
 public:
  // Registers and bits 0..size-1 exist in every table; beyond, the server answers with an
  // "illegal data address" exception.
  static constexpr int kSize = 2000;

  static std::unique_ptr<TestServer> tcp(int port = 0);  // 0: a free port, kept across restarts
  // Serves `unit` only; requests to other units go unanswered, as on a real line.
  static std::unique_ptr<TestServer> rtu(std::string device, int baud, int unit);
  ~TestServer();

  // stop() closes the listening socket (or port) and every connection; start() again serves
  // the same port with the same mapping, like a device that restarts.
  bool start();
  void stop();
  int port() const { return port_; }

  void set_holding(int address, std::vector<std::uint16_t> words);
  void set_input(int address, std::vector<std::uint16_t> words);
  void set_coil(int address, bool v);
  void set_discrete(int address, bool v);
  std::uint16_t holding(int address) const;
  bool coil(int address) const;
  void clear();  // every table back to 0 (a device that lost its state)

  // Requests that touch any address in [first, last] of `table` get exception 02 (illegal
  // data address), as from a unit that does not have them.
  void refuse(Table table, int first, int last);
  void accept(Table table, int address);  // ends the refusals that cover `address`
  // (function code, first address, count) of every read request seen, in order.
  std::uint64_t reads_of(int function_code, int address, int count) const;

  struct Write {
    std::chrono::steady_clock::time_point t;
    int function = 0;  // 5, 6, 15, 16 or 22
    int address = 0;
    std::vector<std::uint16_t> values;  // registers, or 0/1 per coil (22: the OR mask)
  };
  std::vector<Write> writes() const;
  struct Read {
    std::chrono::steady_clock::time_point t;  // just before the reply went out
    int function = 0, address = 0, count = 0;
  };
  // Every read request it answered (not refused, not silenced), in order.
  std::vector<Read> reads() const;
  // When it first answered a read covering `address` of function `function` after `since`.
  std::optional<std::chrono::steady_clock::time_point> first_read_of(int function, int address,
                                                                     std::chrono::steady_clock::time_point since = {}) const;
  // The value each write request put into holding register `address`, in order, with its time.
  std::vector<std::pair<std::chrono::steady_clock::time_point, std::uint16_t>> holding_writes(int address) const;

  std::uint64_t requests(int function_code) const;
  std::uint64_t total_requests() const;
  // Distinct (function code, first address, count) of the read requests seen.
  std::set<std::tuple<int, int, int>> read_shapes() const;
  void reset_counts();

  void set_delay(std::chrono::milliseconds d) { delay_us_ = std::chrono::microseconds(d).count(); }
  void set_delay_us(long long us) { delay_us_ = us; }
  void silence_unit(int unit);
  void answer_unit(int unit);
  void garble_next(int replies) { garble_ = replies; }
  // Runs on the server thread for every request it answers, before the reply, mapping locked.
  void on_request(std::function<void(TestServer&)> hook) { hook_ = std::move(hook); }
  // For hooks: direct register access (the mapping lock is held by the caller).
  std::uint16_t* holding_registers_unlocked();

 private:
  TestServer() = default;
  void serve_tcp();
  void serve_rtu();
  void handle(const std::uint8_t* query, int length, int fd);

  bool is_tcp_ = true;
  std::string device_;
  int baud_ = 115200;
  int rtu_unit_ = 1;
  int port_ = 0;

  _modbus* ctx_ = nullptr;
  _modbus_mapping_t* map_ = nullptr;
  int header_ = 0;
  int listen_fd_ = -1;
  mutable std::mutex mutex_;  // guards map_, counts_, silent_
  std::map<int, std::uint64_t> counts_;
  std::set<std::tuple<int, int, int>> shapes_;
  std::map<std::tuple<int, int, int>, std::uint64_t> shape_counts_;
  std::vector<std::tuple<Table, int, int>> refused_;
  std::vector<Write> writes_;
  std::vector<Read> reads_;
  std::set<int> silent_;
  std::atomic<long long> delay_us_{0};
  std::atomic<int> garble_{0};
  std::function<void(TestServer&)> hook_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace pb::modbus::testing
