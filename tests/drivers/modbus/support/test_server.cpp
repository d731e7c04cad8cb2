#include "test_server.hpp"

#include <arpa/inet.h>
#include <modbus.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>

namespace pb::modbus::testing {

std::unique_ptr<TestServer> TestServer::tcp(int port) {
  std::unique_ptr<TestServer> s(new TestServer());
  s->port_ = port;
  s->map_ = modbus_mapping_new(kSize, kSize, kSize, kSize);
  return s;
}

std::unique_ptr<TestServer> TestServer::rtu(std::string device, int baud, int unit) {
  std::unique_ptr<TestServer> s(new TestServer());
  s->is_tcp_ = false;
  s->device_ = std::move(device);
  s->baud_ = baud;
  s->rtu_unit_ = unit;
  s->map_ = modbus_mapping_new(kSize, kSize, kSize, kSize);
  return s;
}

TestServer::~TestServer() {
  stop();
  modbus_mapping_free(map_);
}

bool TestServer::start() {
  if (running_) return true;
  if (is_tcp_) {
    ctx_ = modbus_new_tcp("127.0.0.1", port_);
    listen_fd_ = modbus_tcp_listen(ctx_, 8);
    if (listen_fd_ < 0) {
      modbus_free(ctx_);
      ctx_ = nullptr;
      return false;
    }
    sockaddr_in a{};
    socklen_t len = sizeof a;
    getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
  } else {
    ctx_ = modbus_new_rtu(device_.c_str(), baud_, 'N', 8, 1);
    modbus_set_slave(ctx_, rtu_unit_);
    if (modbus_connect(ctx_) == -1) {
      modbus_free(ctx_);
      ctx_ = nullptr;
      return false;
    }
  }
  header_ = modbus_get_header_length(ctx_);
  running_ = true;
  thread_ = std::thread([this] {
    ::prctl(PR_SET_TIMERSLACK, 1UL);  // precise sleeps for the paced pass (see handle())
    is_tcp_ ? serve_tcp() : serve_rtu();
  });
  return true;
}

void TestServer::stop() {
  if (!running_) return;
  running_ = false;
  thread_.join();
  if (listen_fd_ >= 0) ::close(listen_fd_);
  listen_fd_ = -1;
  if (!is_tcp_) modbus_close(ctx_);
  modbus_free(ctx_);
  ctx_ = nullptr;
}

void TestServer::serve_tcp() {
  std::vector<int> clients;
  std::vector<std::uint8_t> query(MODBUS_TCP_MAX_ADU_LENGTH);
  while (running_) {
    std::vector<pollfd> fds{{listen_fd_, POLLIN, 0}};
    for (int c : clients) fds.push_back({c, POLLIN, 0});
    if (::poll(fds.data(), fds.size(), 20) <= 0) continue;
    if (fds[0].revents & POLLIN) {
      const int c = ::accept(listen_fd_, nullptr, nullptr);
      if (c >= 0) clients.push_back(c);
    }
    for (std::size_t i = 1; i < fds.size(); ++i) {
      if (!fds[i].revents) continue;
      modbus_set_socket(ctx_, fds[i].fd);
      const int rc = modbus_receive(ctx_, query.data());
      if (rc > 0) {
        handle(query.data(), rc, fds[i].fd);
      } else if (rc == -1) {
        ::close(fds[i].fd);
        std::erase(clients, fds[i].fd);
      }
    }
  }
  for (int c : clients) ::close(c);
  modbus_set_socket(ctx_, -1);
}

void TestServer::serve_rtu() {
  std::vector<std::uint8_t> query(MODBUS_RTU_MAX_ADU_LENGTH);
  const int fd = modbus_get_socket(ctx_);
  while (running_) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0) continue;
    if (p.revents & (POLLHUP | POLLERR)) {
      // The other end of the pty is gone (the "adapter" was unplugged): wait for stop().
      ::usleep(20000);
      continue;
    }
    const int rc = modbus_receive(ctx_, query.data());
    if (rc > 0) handle(query.data(), rc, fd);
    else if (rc == -1) modbus_flush(ctx_);
  }
}

namespace {
Table table_of(int function) {
  switch (function) {
    case 1: case 5: case 15: return Table::coil;
    case 2: return Table::discrete;
    case 4: return Table::input;
    default: return Table::holding;
  }
}
}  // namespace

void TestServer::handle(const std::uint8_t* query, int length, int fd) {
  const int unit = query[header_ - 1];
  const int function = query[header_];
  const int address = (query[header_ + 1] << 8) | query[header_ + 2];
  const int word = (query[header_ + 3] << 8) | query[header_ + 4];
  const int count = function == 5 || function == 6 || function == 22 ? 1 : word;
  bool refuse = false;
  {
    std::lock_guard lk(mutex_);
    ++counts_[function];
    if (function >= 1 && function <= 4) {
      shapes_.emplace(function, address, word);
      ++shape_counts_[{function, address, word}];
    }
    if (silent_.count(unit)) return;
    for (const auto& [t, first, last] : refused_)
      refuse = refuse || (t == table_of(function) && address <= last && address + count - 1 >= first);
  }
  if (refuse) {
    std::lock_guard lk(mutex_);
    modbus_reply_exception(ctx_, query, MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS);
    return;
  }
  if (const auto us = delay_us_.load(); us > 0) {
    // Sleep to just short of the deadline, then spin: the benchmark's paced RTU pass
    // emulates wire time in the millisecond range, where a plain sleep overshoots by the
    // scheduler's slack and would understate the line rate.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::microseconds(us);
    if (us > 400) std::this_thread::sleep_until(deadline - std::chrono::microseconds(300));
    while (std::chrono::steady_clock::now() < deadline) {
    }
  }
  if (!is_tcp_ && garble_ > 0) {
    --garble_;
    // A reply whose CRC does not match: what line noise does to a frame.
    const std::uint8_t bad[] = {std::uint8_t(unit), std::uint8_t(function), 0x02, 0x12, 0x34, 0xde, 0xad};
    [[maybe_unused]] auto n = ::write(fd, bad, sizeof bad);
    return;
  }
  std::lock_guard lk(mutex_);
  if (hook_) hook_(*this);
  const auto replied_at = std::chrono::steady_clock::now();
  if (modbus_reply(ctx_, query, length, map_) <= 0) return;
  if (function >= 1 && function <= 4) {
    reads_.push_back({replied_at, function, address, word});
  } else {
    Write w{replied_at, function, address, {}};
    const std::uint8_t* data = query + header_ + 6;  // after the byte count of 15 and 16
    switch (function) {
      case 5: w.values = {std::uint16_t(word == 0xFF00 ? 1 : 0)}; break;
      case 6: w.values = {std::uint16_t(word)}; break;
      case 15:
        for (int i = 0; i < word; ++i) w.values.push_back((data[i / 8] >> (i % 8)) & 1);
        break;
      case 16:
        for (int i = 0; i < word; ++i) w.values.push_back(std::uint16_t((data[2 * i] << 8) | data[2 * i + 1]));
        break;
      case 22: w.values = {std::uint16_t((query[header_ + 5] << 8) | query[header_ + 6])}; break;
      default: break;
    }
    if (function == 5 || function == 6 || function == 15 || function == 16 || function == 22) writes_.push_back(std::move(w));
  }
}

std::vector<TestServer::Read> TestServer::reads() const {
  std::lock_guard lk(mutex_);
  return reads_;
}

std::optional<std::chrono::steady_clock::time_point> TestServer::first_read_of(
    int function, int address, std::chrono::steady_clock::time_point since) const {
  for (const auto& r : reads())
    if (r.function == function && r.address <= address && address < r.address + r.count && r.t >= since) return r.t;
  return std::nullopt;
}

void TestServer::refuse(Table table, int first, int last) {
  std::lock_guard lk(mutex_);
  refused_.emplace_back(table, first, last);
}

void TestServer::accept(Table table, int address) {
  std::lock_guard lk(mutex_);
  std::erase_if(refused_, [&](const auto& r) {
    return std::get<0>(r) == table && std::get<1>(r) <= address && address <= std::get<2>(r);
  });
}

std::uint64_t TestServer::reads_of(int function_code, int address, int count) const {
  std::lock_guard lk(mutex_);
  auto it = shape_counts_.find({function_code, address, count});
  return it == shape_counts_.end() ? 0 : it->second;
}

std::vector<TestServer::Write> TestServer::writes() const {
  std::lock_guard lk(mutex_);
  return writes_;
}

std::vector<std::pair<std::chrono::steady_clock::time_point, std::uint16_t>> TestServer::holding_writes(int address) const {
  std::vector<std::pair<std::chrono::steady_clock::time_point, std::uint16_t>> out;
  for (const auto& w : writes())
    if (w.function == 6 || w.function == 16)
      for (std::size_t i = 0; i < w.values.size(); ++i)
        if (w.address + int(i) == address) out.emplace_back(w.t, w.values[i]);
  return out;
}

void TestServer::set_holding(int address, std::vector<std::uint16_t> words) {
  std::lock_guard lk(mutex_);
  for (std::size_t i = 0; i < words.size(); ++i) map_->tab_registers[address + int(i)] = words[i];
}

void TestServer::set_input(int address, std::vector<std::uint16_t> words) {
  std::lock_guard lk(mutex_);
  for (std::size_t i = 0; i < words.size(); ++i) map_->tab_input_registers[address + int(i)] = words[i];
}

void TestServer::set_coil(int address, bool v) {
  std::lock_guard lk(mutex_);
  map_->tab_bits[address] = v;
}

void TestServer::set_discrete(int address, bool v) {
  std::lock_guard lk(mutex_);
  map_->tab_input_bits[address] = v;
}

std::uint16_t TestServer::holding(int address) const {
  std::lock_guard lk(mutex_);
  return map_->tab_registers[address];
}

bool TestServer::coil(int address) const {
  std::lock_guard lk(mutex_);
  return map_->tab_bits[address] != 0;
}

void TestServer::clear() {
  std::lock_guard lk(mutex_);
  for (int i = 0; i < kSize; ++i) {
    map_->tab_bits[i] = map_->tab_input_bits[i] = 0;
    map_->tab_registers[i] = map_->tab_input_registers[i] = 0;
  }
}

std::uint64_t TestServer::requests(int function_code) const {
  std::lock_guard lk(mutex_);
  auto it = counts_.find(function_code);
  return it == counts_.end() ? 0 : it->second;
}

std::uint64_t TestServer::total_requests() const {
  std::lock_guard lk(mutex_);
  std::uint64_t n = 0;
  for (const auto& [fc, c] : counts_) n += c;
  return n;
}

std::set<std::tuple<int, int, int>> TestServer::read_shapes() const {
  std::lock_guard lk(mutex_);
  return shapes_;
}

void TestServer::reset_counts() {
  std::lock_guard lk(mutex_);
  counts_.clear();
  shapes_.clear();
  shape_counts_.clear();
}

void TestServer::silence_unit(int unit) {
  std::lock_guard lk(mutex_);
  silent_.insert(unit);
}

void TestServer::answer_unit(int unit) {
  std::lock_guard lk(mutex_);
  silent_.erase(unit);
}

std::uint16_t* TestServer::holding_registers_unlocked() { return map_->tab_registers; }

}  // namespace pb::modbus::testing
