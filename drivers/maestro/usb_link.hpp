#pragma once
// The Maestro's native USB interface through libusb-1.0: vendor control transfers on endpoint 0
// (usb_requests.hpp). Opened by vendor id 0x1ffb and the Maestro product ids (only the model's
// when `model:` is set), plus the serial number when given; a failed open names what was found.
//
// Transfers are synchronous, with a short timeout, made on the loop thread. Why not a worker
// thread: a Maestro answers a control transfer within a USB frame or two (1-2 ms at full speed),
// a poll is one or two transfers and a batch of targets a handful, so the loop is held for a few
// milliseconds at most, while a worker would need a queue, locking and posting results back for
// each. The timeout (kTransferTimeout) bounds the worst case when a device hangs; after a timeout
// the poll fails (degraded) and a vanished device (NO_DEVICE, IO, PIPE) is reported lost.
//
// A fresh libusb context is made for each open: without udevd (containers, the test VM) libusb's
// device list is the one it scanned at libusb_init, so a Maestro plugged in later would not be
// seen by an old context.
#include <chrono>
#include <memory>

#include "drivers/maestro/link.hpp"
#include "drivers/maestro/usb_requests.hpp"

namespace pb::maestro {

inline constexpr std::chrono::milliseconds kTransferTimeout{100};

class UsbLink final : public Link {
 public:
  // `model` nullptr: any Maestro product id.
  UsbLink(const Model* model, std::optional<std::string> serial);
  ~UsbLink() override;

  bool open(std::string& what) override;
  void close() override;
  bool is_open() const override;
  unsigned channel_count() const override;
  void send(std::span<const Command> commands) override;
  void query(const std::vector<std::uint8_t>& channels, Reply reply) override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace pb::maestro
