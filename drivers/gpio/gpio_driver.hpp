#pragma once
// GPIO lines of one chip in the Asio loop (libgpiod 1.6, v1 uAPI).
//
// Channels (see gpio_channels.hpp): each `inputs:` name (0/1), NAME.R.C for each key of each
// `matrix:` (0/1, 1 = pressed), each `outputs:` name (write: >= 0.5 is on).
//
// Inputs: one edge-event request per line; its event fd joins the loop through a
//   posix::stream_descriptor (async_wait(wait_read); the fd is libgpiod's, so the descriptor is
//   released, never closed). Every wakeup reads all pending events, in order, each with the
//   kernel's timestamp (converted to steady_clock), through the line's Debouncer; a pending
//   level is committed by one debounce timer. No polling. On each (re)open every input's level
//   is read and delivered, so switches match the panel at start.
// Matrix: a timer ticks scan_hz * rows times a second. Each tick reads the columns of the row
//   driven since the previous tick, debounces per key, then drives the next row. With
//   `idle_rows: released` (default) rows are requested open-drain (active-low) or open-source
//   (active-high): the rows not driven are high impedance (chips without open-drain support
//   get it emulated by the kernel, which switches the line to input), so two keys pressed in
//   one column cannot short a driven row to an idle one and no current flows through idle
//   rows. `idle_rows: driven` drives idle rows inactive (push-pull; for matrices with a diode
//   per key, and for gpio-sim, which cannot show a released line).
// Outputs: write() keeps the latest value per line, flush() (once per loop turn, by the daemon)
//   sets every output line at once in one ioctl (lamps of one change set change together);
//   release() does nothing (a lamp stays as written; write 0 to turn it off). While the chip
//   is away the latest values are kept; on reopen the lines are requested with them. A line is
//   driven inactive (lamp off) from the moment it is requested until its first value, except
//   after a reload: stop() leaves each output's level in the DriverMemory ("<device>/<output>")
//   and the next driver requests the line with it, so a lit lamp does not blink.
// States:
//   offline  the chip is missing or vanished, or a line is unknown or busy (the reason names
//            the chip and the line, with the chip's line names); reopened with backoff
//            (reconnect_ms). A vanished chip is noticed by an fd error or by a presence check
//            every 500 ms (a removed chip does not wake v1 event fds on every kernel).
//   online   every line is requested.
#include <memory>
#include <string>

#include "drivers/common/pimpl_driver.hpp"
#include "drivers/gpio/gpio_settings.hpp"

namespace pb::gpio {

// The driver's state, shared with the loop handlers it posts (gpio_driver.cpp).
struct GpioDriverImpl;

class GpioDriver final : public drivers::PimplDriver<GpioDriverImpl> {
 public:
  // `memory`: output levels kept across a reload (a lamp lit before it stays lit while the new
  // panel starts, instead of being requested off until its first write).
  GpioDriver(std::string name, GpioSettings settings, std::shared_ptr<drivers::DriverMemory> memory = {});
};

std::unique_ptr<drivers::Driver> make_gpio_driver(std::string name, const GpioSettings& settings,
                                                  std::shared_ptr<drivers::DriverMemory> memory = {});

}  // namespace pb::gpio
