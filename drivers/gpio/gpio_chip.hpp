#pragma once
// A small, stable wrapper around one GPIO chip for code that drives raw output lines (the gpio
// family's outputs and matrix rows, the stepper family's step/dir/enable lines). libgpiod stays
// behind this header (Debian 12 has the v1 API; v2 requests lines differently), so a move to v2
// changes gpio_chip.cpp only.
//
//   auto chip = pb::gpio::GpioChip::open("gpiochip0");            // or "/dev/gpiochip0", "0",
//                                                                  // or a label "pinctrl-bcm2835"
//   auto lines = pb::gpio::OutputLines::request(chip, {{"17"}, {"GPIO27", true}}, "panelbridge");
//   lines.set_values({true, false});                               // one ioctl for all lines
//   lines.set(0, false);
//
// Every failure throws GpioError with a message that names the chip and the line, and what is
// there instead (the chips present, the chip's line names, the consumer holding a busy line).
// Handles are cheap to copy (shared); lines are released when the last copy goes.
// Not thread-safe: use each chip and its lines from one thread (the Asio loop).
#include <cstddef>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pb::gpio {

class GpioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LineInfo {
  unsigned offset = 0;
  std::string name;      // empty when the chip names no lines
  std::string consumer;  // who holds it, empty when free
  bool used = false;
};

class GpioChip {
 public:
  GpioChip() = default;  // no chip; open() makes one

  // `spec`: a chip name (gpiochip0), a /dev path, a number (0) or a label. Throws GpioError
  // naming `spec` and listing the chips present ("none" on a machine without GPIO).
  static GpioChip open(const std::string& spec);

  explicit operator bool() const { return impl_ != nullptr; }
  const std::string& name() const;   // gpiochip0
  const std::string& label() const;  // pinctrl-bcm2835, gpio-sim.0-node0
  const std::string& path() const;   // /dev/gpiochip0
  unsigned num_lines() const;
  // "name (label)", for messages.
  std::string describe() const;

  // The offset of `line`: a decimal offset ("17") or a line name ("GPIO17"). Throws GpioError
  // naming the line and the chip, with the chip's line names (or its offset range).
  unsigned resolve(std::string_view line) const;
  std::vector<LineInfo> lines() const;
  // "GPIO17, GPIO18, ..." or "offsets 0..N-1 (the chip names no lines)".
  std::string line_names() const;

  // False once the chip's device node is gone or belongs to another device (the chip was
  // removed). A removed chip does not wake the lines' fds on every kernel, so callers that
  // must notice check this now and then.
  bool present() const;

  struct Impl;
  const std::shared_ptr<Impl>& impl() const { return impl_; }  // for gpio_chip.cpp's friends

 private:
  std::shared_ptr<Impl> impl_;
};

struct OutputLine {
  std::string line;          // offset or name, as GpioChip::resolve takes it
  bool active_low = false;   // on = physically low
  bool initial = false;      // the value (on/off) while requesting
  bool open_drain = false;   // physical high = not driven (high impedance): for active-low lines
  bool open_source = false;  // physical low = not driven: for active-high lines
};

class OutputLines {
 public:
  OutputLines() = default;  // holds nothing

  // Requests all `lines` of `chip` as outputs in one request. Throws GpioError naming the line
  // and chip when a line is unknown or busy (with the consumer holding it).
  static OutputLines request(const GpioChip& chip, const std::vector<OutputLine>& lines,
                             const std::string& consumer);

  explicit operator bool() const { return impl_ != nullptr; }
  std::size_t size() const;
  unsigned offset(std::size_t index) const;
  // Sets one line (on = active). Throws GpioError when the chip is gone.
  void set(std::size_t index, bool on);
  // Sets every line at once (on.size() == size()), in one ioctl.
  void set_values(const std::vector<bool>& on);
  // The values last set (what the lines drive).
  const std::vector<bool>& values() const;
  // Gives the lines back to the kernel (they keep their last level on most chips).
  void release();

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace pb::gpio
