#pragma once
// A fake PCA9685 behind the I2cTransport interface (there is no I2C bus in unit tests): a
// 256-byte register file with auto-increment, a log of every transfer, and switches to make the
// bus vanish or the chip stop ACKing. It keeps what was written; it does not model the
// chip's own bit changes (RESTART clearing itself), like i2c-stub in the VM tests.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "drivers/i2c/i2c_transport.hpp"

namespace pb::i2c {

struct FakePca9685 {
  struct Transfer {
    std::uint8_t reg;
    std::vector<std::uint8_t> bytes;
    std::uint8_t mode1_before;  // MODE1 when the transfer arrived
  };
  std::array<std::uint8_t, 256> regs{};
  std::vector<Transfer> log;
  bool bus_present = true;  // false: the opener fails (no /dev/i2c-N)
  bool acks = true;         // false: every transfer fails (chip unpowered or unplugged)
  int opens = 0;
  int attempts = 0;  // opener calls, successful or not

  FakePca9685() {
    regs[0x00] = 0x11;  // power-on MODE1: SLEEP | ALLCALL
    regs[0x01] = 0x04;
    regs[0xFE] = 0x1E;
    for (int c = 0; c < 16; ++c) regs[0x06 + 4 * c + 3] = 0x10;
  }

  struct Link : I2cTransport {
    FakePca9685* chip;
    explicit Link(FakePca9685* c) : chip(c) {}
    bool write(std::uint8_t reg, std::span<const std::uint8_t> bytes, std::string& why) override {
      if (!chip->acks) {
        why = "write: Remote I/O error (no ACK from the chip)";
        return false;
      }
      chip->log.push_back({reg, std::vector<std::uint8_t>(bytes.begin(), bytes.end()), chip->regs[0]});
      for (std::size_t i = 0; i < bytes.size(); ++i) chip->regs[(reg + i) & 0xFF] = bytes[i];
      return true;
    }
  };

  TransportOpener opener() {
    return [this](std::string& why) -> std::unique_ptr<I2cTransport> {
      ++attempts;
      if (!bus_present) {
        why = "cannot open /dev/i2c-7: No such file or directory";
        return nullptr;
      }
      ++opens;
      return std::make_unique<Link>(this);
    };
  }

  // OFF count of a channel as the chip holds it (bit 4 of OFF_H is full off: -1).
  int off(int channel) const {
    const int base = 0x06 + 4 * channel;
    if (regs[base + 3] & 0x10) return -1;
    return regs[base + 2] | ((regs[base + 3] & 0x0F) << 8);
  }
  int on(int channel) const { return regs[0x06 + 4 * channel] | (regs[0x06 + 4 * channel + 1] << 8); }
};

}  // namespace pb::i2c
