// mf_board_sim: the real MobiFlight firmware (an ELF built by build_firmware.sh) running in
// simavr on an ATmega2560 at 16 MHz, with USART0 on a pseudo-terminal and its pins driven and
// watched in simulated time. The firmware tests run `panelbridge run` against the pty.
//
//   mf_board_sim --elf F --link PATH [--max7219 DIN,CLK,CS] [--lcd ADDR,COLS,ROWS]
//                [--stepper P1,P2,P3,P4] [--servo PIN] [--pwm PIN]
//
// PATH becomes a symlink to the pty's slave (a board's stable /dev/serial/by-id name). When a
// program opens it (the pty's master stops reporting POLLHUP) the AVR is reset between two
// instructions, as DTR resets a Mega; what the board sends while nobody has the port open is
// dropped. Bytes from the host enter the UART at its baud rate (simavr's XON/XOFF).
//
// Control: one command per line on stdin, one answer line on stdout ("ok ..." or "err ...").
// Commands run in simulated time (the AVR's cycle counter), never in wall time:
//   pin P 0|1             drive input pin P (kept across resets; every other pin idles high)
//   turn A B N US         N detents (negative: B leads) on encoder pins A,B: each detent a
//                         full quadrature cycle, US microseconds per phase; answers when done
//   adc CH MV             analog input CH (0..15) at MV millivolts
//   wait MS               answers after MS milliseconds of simulated time
//   servo                 "ok WIDTH_US PULSES": the last pulse on the servo pin
//   steps                 "ok NET": the stepper's net full steps (+ = increasing position)
//   idle MS               answers when the stepper made no step for MS ms (at most 60 s)
//   pwm                   "ok DUTY HIGH_US PERIOD_US": the PWM pin's last period
//   level P               "ok 0|1": an output pin's level
//   max7219 M             "ok D7 D6 ... D0 INTENSITY SHUTDOWN": module M's digit registers (decimal)
//   lcd                   "ok |LINE|LINE|...": the HD44780's DDRAM rows, decoded from the I2C
//                         bytes the firmware writes to the PCF8574
//   reset                 the reset button (the AVR restarts; EEPROM kept)
//   mute 0|1              1: the board's UART output is dropped (a board that never answers)
//   garbage TEXT          TEXT (C escapes \xNN, \r, \n) goes to the host as if the board sent it
//   stats                 "ok OPENS BOOTS": times the port was opened (DTR), times the AVR started
//   unplug / replug       the pty goes away (EIO for the host) / a new one behind PATH, power-up
//   time                  "ok MS": simulated milliseconds since power-up
//   quit
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <array>
#include <deque>
#include <memory>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

extern "C" {
#include <simavr/avr_adc.h>
#include <simavr/avr_eeprom.h>
#include <simavr/avr_ioport.h>
#include <simavr/avr_twi.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_irq.h>
}

namespace {

// Arduino Mega 2560: digital pin -> (port, bit), from the board's pinout (D0..D69).
struct PortBit {
  char port;
  int bit;
};
const PortBit kMegaPins[70] = {
    {'E', 0}, {'E', 1}, {'E', 4}, {'E', 5}, {'G', 5}, {'E', 3}, {'H', 3}, {'H', 4}, {'H', 5}, {'H', 6},  // 0-9
    {'B', 4}, {'B', 5}, {'B', 6}, {'B', 7}, {'J', 1}, {'J', 0}, {'H', 1}, {'H', 0}, {'D', 3}, {'D', 2},  // 10-19
    {'D', 1}, {'D', 0}, {'A', 0}, {'A', 1}, {'A', 2}, {'A', 3}, {'A', 4}, {'A', 5}, {'A', 6}, {'A', 7},  // 20-29
    {'C', 7}, {'C', 6}, {'C', 5}, {'C', 4}, {'C', 3}, {'C', 2}, {'C', 1}, {'C', 0}, {'D', 7}, {'G', 2},  // 30-39
    {'G', 1}, {'G', 0}, {'L', 7}, {'L', 6}, {'L', 5}, {'L', 4}, {'L', 3}, {'L', 2}, {'L', 1}, {'L', 0},  // 40-49
    {'B', 3}, {'B', 2}, {'B', 1}, {'B', 0}, {'F', 0}, {'F', 1}, {'F', 2}, {'F', 3}, {'F', 4}, {'F', 5},  // 50-59
    {'F', 6}, {'F', 7}, {'K', 0}, {'K', 1}, {'K', 2}, {'K', 3}, {'K', 4}, {'K', 5}, {'K', 6}, {'K', 7},  // 60-69
};
constexpr uint32_t kHz = 16000000;
constexpr avr_cycle_count_t kCyclesPerMs = kHz / 1000;

std::vector<int> numbers(const std::string& s) {
  std::vector<int> out;
  for (const char* p = s.c_str(); *p;) {
    char* end = nullptr;
    out.push_back(static_cast<int>(std::strtol(p, &end, 0)));
    if (end == p) break;
    p = *end == ',' ? end + 1 : end;
  }
  return out;
}

struct Sim {
  avr_t* avr = nullptr;
  std::string link;
  int master = -1;
  bool open = false;  // the host has the slave open
  bool xoff = false;
  std::deque<uint8_t> rx;  // host -> board, waiting for the UART
  bool reset_pending = false;
  bool mute = false;
  int opens = 0, boots = 1;
  std::map<int, int> driven;  // pin -> level the test drives
  std::map<int, int> adc_mv;

  // Watchers.
  int max_din = -1, max_clk = -1, max_cs = -1;
  std::vector<int> max_bits;
  std::map<int, std::array<int, 16>> max_regs;  // module -> register file (0..15)
  int lcd_addr = -1, lcd_cols = 16, lcd_rows = 2;
  bool twi_selected = false;
  int pcf_prev = 0;
  bool lcd_4bit = false, lcd_high_half = true;
  int lcd_nibble = 0;
  int lcd_ddram_addr = 0;
  bool lcd_cgram = false;
  std::array<char, 128> ddram{};
  std::vector<int> stepper;  // P1..P4 (board order)
  int step_phase = -1;
  long steps = 0;
  avr_cycle_count_t last_step = 0;
  int servo_pin = -1;
  avr_cycle_count_t servo_rise = 0;
  double servo_us = 0;
  long servo_pulses = 0;
  int pwm_pin = -1;
  avr_cycle_count_t pwm_rise = 0, pwm_fall = 0, pwm_prev_rise = 0;
  double pwm_high_us = 0, pwm_period_us = 0;
  std::map<int, int> levels;  // watched output pins

  avr_irq_t* uart_in = nullptr;
  avr_irq_t* twi_ack = nullptr;  // ours, connected to the TWI's input

  avr_irq_t* pin_irq(int pin) {
    const auto& pb = kMegaPins[pin];
    return avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(pb.port), pb.bit);
  }
  int level(int pin) const {
    auto it = levels.find(pin);
    return it == levels.end() ? 0 : it->second;
  }
};

Sim g;

void say(const std::string& s) {
  std::fputs((s + "\n").c_str(), stdout);
  std::fflush(stdout);
}

// ---- UART ----
void on_uart_out(avr_irq_t*, uint32_t value, void*) {
  if (!g.open || g.master < 0 || g.mute) return;  // nobody listening: lost, as on a real port
  const uint8_t b = static_cast<uint8_t>(value);
  [[maybe_unused]] ssize_t n = ::write(g.master, &b, 1);
}
void on_xon(avr_irq_t*, uint32_t, void*) { g.xoff = false; }
void on_xoff(avr_irq_t*, uint32_t, void*) { g.xoff = true; }

void feed_uart() {
  while (!g.xoff && !g.rx.empty()) {
    const uint8_t b = g.rx.front();
    g.rx.pop_front();
    avr_raise_irq(g.uart_in, b);
  }
}

// ---- pins watched ----
void max7219_latch() {
  const std::size_t words = g.max_bits.size() / 16;
  for (std::size_t w = 0; w < words; ++w) {
    int v = 0;
    for (int i = 0; i < 16; ++i) v = (v << 1) | g.max_bits[w * 16 + static_cast<std::size_t>(i)];
    const int module = static_cast<int>(words - 1 - w);  // the last word shifted stays in chip 0
    const int reg = (v >> 8) & 0x0F;
    if (reg != 0) g.max_regs[module][static_cast<std::size_t>(reg)] = v & 0xFF;
  }
  g.max_bits.clear();
}

void stepper_changed() {
  // MFStepper: AccelStepper(FULL4WIRE, pin4, pin2, pin1, pin3); its step4() writes the full-step
  // patterns 0101, 0110, 1010, 1001 over those four pins (one pin at a time: patterns in
  // between are not steps).
  const int mask = g.level(g.stepper[3]) | g.level(g.stepper[1]) << 1 | g.level(g.stepper[0]) << 2 | g.level(g.stepper[2]) << 3;
  static const int kPhases[4] = {0b0101, 0b0110, 0b1010, 0b1001};
  int phase = -1;
  for (int i = 0; i < 4; ++i)
    if (kPhases[i] == mask) phase = i;
  if (phase < 0 || phase == g.step_phase) return;
  if (g.step_phase >= 0) {
    const int d = (phase - g.step_phase + 4) % 4;
    g.steps += d == 1 ? 1 : d == 3 ? -1 : 0;
    g.last_step = g.avr->cycle;
  }
  g.step_phase = phase;
}

void on_pin(avr_irq_t*, uint32_t value, void* param) {
  const int pin = static_cast<int>(reinterpret_cast<intptr_t>(param));
  const int before = g.level(pin);
  const int v = value ? 1 : 0;
  g.levels[pin] = v;
  if (before == v) return;
  const auto now = g.avr->cycle;
  if (pin == g.max_clk && v == 1) g.max_bits.push_back(g.level(g.max_din));
  if (pin == g.max_cs && v == 0) g.max_bits.clear();
  if (pin == g.max_cs && v == 1) max7219_latch();
  if (pin == g.servo_pin) {
    if (v) g.servo_rise = now;
    else if (g.servo_rise) g.servo_us = static_cast<double>(now - g.servo_rise) * 1e6 / kHz, ++g.servo_pulses;
  }
  if (pin == g.pwm_pin) {
    if (v) {
      if (g.pwm_rise) {
        g.pwm_period_us = static_cast<double>(now - g.pwm_rise) * 1e6 / kHz;
        if (g.pwm_fall > g.pwm_rise) g.pwm_high_us = static_cast<double>(g.pwm_fall - g.pwm_rise) * 1e6 / kHz;
      }
      g.pwm_rise = now;
    } else {
      g.pwm_fall = now;
    }
  }
  for (int p : g.stepper)
    if (p == pin) stepper_changed();
}

// ---- I2C: a PCF8574 at lcd_addr, feeding a HD44780 in 4-bit mode ----
void lcd_byte(bool rs, int b) {
  if (!rs) {
    if (b & 0x80) {
      g.lcd_ddram_addr = b & 0x7F;
      g.lcd_cgram = false;
    } else if (b & 0x40) {
      g.lcd_cgram = true;
    } else if (b & 0x20) {
      g.lcd_4bit = (b & 0x10) == 0;
    } else if (b == 0x01) {
      g.ddram.fill(' ');
      g.lcd_ddram_addr = 0;
    } else if ((b & 0xFE) == 0x02) {
      g.lcd_ddram_addr = 0;
    }
    return;
  }
  if (g.lcd_cgram) return;
  g.ddram[static_cast<std::size_t>(g.lcd_ddram_addr & 0x7F)] = static_cast<char>(b);
  g.lcd_ddram_addr = (g.lcd_ddram_addr + 1) & 0x7F;
}

void pcf_write(int v) {
  const bool en_fell = (g.pcf_prev & 0x04) && !(v & 0x04);
  if (en_fell) {
    const bool rs = g.pcf_prev & 0x01;
    const int nibble = (g.pcf_prev >> 4) & 0x0F;
    if (!g.lcd_4bit) {  // 8-bit mode (power-on): D3..D0 are not wired, read as 0
      lcd_byte(rs, nibble << 4);
      g.lcd_high_half = true;
    } else if (g.lcd_high_half) {
      g.lcd_nibble = nibble;
      g.lcd_high_half = false;
    } else {
      lcd_byte(rs, g.lcd_nibble << 4 | nibble);
      g.lcd_high_half = true;
    }
  }
  g.pcf_prev = v;
}

void on_twi(avr_irq_t*, uint32_t value, void*) {
  avr_twi_msg_irq_t m;
  m.u.v = value;
  if (m.u.twi.msg & TWI_COND_STOP) g.twi_selected = false;
  if (m.u.twi.msg & TWI_COND_START) {
    g.twi_selected = (m.u.twi.addr >> 1) == g.lcd_addr;
    if (g.twi_selected) avr_raise_irq(g.twi_ack, avr_twi_irq_msg(TWI_COND_ACK, m.u.twi.addr, 1));
  }
  if (g.twi_selected && (m.u.twi.msg & TWI_COND_WRITE)) {
    avr_raise_irq(g.twi_ack, avr_twi_irq_msg(TWI_COND_ACK, m.u.twi.addr, 1));
    pcf_write(m.u.twi.data);
  }
}

// ---- the board ----
// A port's input pins idle high (pull-ups, open switches) but where the test drives one low. The
// level is the port's "external" value too, so it holds when the firmware (re)configures the pin
// (pinMode INPUT_PULLUP after the level was set: a home switch closed at boot).
void set_external(char port) {
  avr_ioport_external_t e{};
  e.name = static_cast<unsigned long>(port);
  e.mask = 0xFF;
  e.value = 0xFF;
  for (auto [pin, level] : g.driven)
    if (kMegaPins[pin].port == port && level == 0) e.value &= static_cast<unsigned long>(~(1u << kMegaPins[pin].bit) & 0xFF);
  avr_ioctl(g.avr, AVR_IOCTL_IOPORT_SET_EXTERNAL(port), &e);
}

void drive(int pin, int level) {
  g.driven[pin] = level;
  set_external(kMegaPins[pin].port);
  avr_raise_irq(g.pin_irq(pin), static_cast<uint32_t>(level));
}

bool watched(int pin) {
  if (pin == g.max_din || pin == g.max_clk || pin == g.max_cs || pin == g.servo_pin || pin == g.pwm_pin) return true;
  for (int p : g.stepper)
    if (p == pin) return true;
  return false;
}

// Every input pin at its level. simavr filters an IRQ raised with the value it already has, and a
// reset clears the PIN registers but not the IRQs' values: after a reset each input pin is
// raised low then to its level, so its PIN bit is set again (the README's trap).
void drive_inputs() {
  for (char port = 'A'; port <= 'L'; ++port) set_external(port);
  for (int pin = 2; pin < 70; ++pin) {  // 0 and 1 are USART0's
    if (watched(pin)) continue;
    auto it = g.driven.find(pin);
    const uint32_t level = it == g.driven.end() ? 1u : static_cast<uint32_t>(it->second);
    avr_raise_irq(g.pin_irq(pin), level ^ 1u);
    avr_raise_irq(g.pin_irq(pin), level);
  }
  for (auto [ch, mv] : g.adc_mv) avr_raise_irq(avr_io_getirq(g.avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + ch), static_cast<uint32_t>(mv));
}

void reset_board() {
  avr_reset(g.avr);
  ++g.boots;
  g.rx.clear();
  g.xoff = false;
  g.pcf_prev = 0;
  g.lcd_4bit = false;
  g.lcd_high_half = true;
  g.max_bits.clear();
  // What the pins showed before the reset is history: measure afresh.
  g.max_regs.clear();
  g.pwm_rise = g.pwm_fall = 0;
  g.pwm_high_us = g.pwm_period_us = 0;
  g.servo_rise = 0;
  g.servo_us = 0;
  g.ddram.fill(' ');
  drive_inputs();
}

bool open_pty() {
  int slave = -1;
  char name[128];
  if (::openpty(&g.master, &slave, name, nullptr, nullptr) != 0) return false;
  // Raw, no echo, like the Mega's USB serial port (the settings stay while the master is open).
  termios t{};
  ::tcgetattr(slave, &t);
  ::cfmakeraw(&t);
  ::tcsetattr(slave, TCSANOW, &t);
  ::close(slave);
  ::fcntl(g.master, F_SETFL, O_NONBLOCK);
  std::error_code ec;
  std::filesystem::remove(g.link, ec);
  std::filesystem::create_symlink(name, g.link, ec);
  g.open = false;
  return !ec;
}

void close_pty() {
  if (g.master >= 0) ::close(g.master);
  g.master = -1;
  g.open = false;
  std::error_code ec;
  std::filesystem::remove(g.link, ec);
}

// Host <-> pty, and the port's open state (DTR).
void poll_pty() {
  if (g.master < 0) return;
  pollfd p{g.master, POLLIN, 0};
  ::poll(&p, 1, 0);
  const bool open = (p.revents & POLLHUP) == 0;
  if (open && !g.open) g.reset_pending = true, ++g.opens;  // DTR rose: the Mega resets
  g.open = open;
  if (p.revents & POLLIN) {
    uint8_t buf[256];
    for (ssize_t n; (n = ::read(g.master, buf, sizeof buf)) > 0;) g.rx.insert(g.rx.end(), buf, buf + n);
  }
}

double ms() { return static_cast<double>(g.avr->cycle) / kCyclesPerMs; }

// A command that takes simulated time: checked every millisecond.
std::function<bool()> pending;  // returns true when done (it answered)

void command(const std::string& line) {
  char word[32] = {0};
  std::sscanf(line.c_str(), "%31s", word);
  const std::string cmd = word;
  const auto args = numbers(line.size() > cmd.size() ? line.substr(cmd.size()) : std::string());
  auto need = [&](std::size_t n) {
    if (args.size() >= n) return true;
    say("err " + cmd + " needs " + std::to_string(n) + " numbers");
    return false;
  };
  if (cmd == "pin") {
    if (!need(2) || args[0] < 0 || args[0] >= 70) return say("err pin 0..69");
    drive(args[0], args[1] ? 1 : 0);
    return say("ok");
  }
  if (cmd == "adc") {
    if (!need(2)) return;
    g.adc_mv[args[0]] = args[1];
    avr_raise_irq(avr_io_getirq(g.avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + args[0]), static_cast<uint32_t>(args[1]));
    return say("ok");
  }
  if (cmd == "wait") {
    if (!need(1)) return;
    const double until = ms() + args[0];
    pending = [until] {
      if (ms() < until) return false;
      say("ok");
      return true;
    };
    return;
  }
  if (cmd == "turn") {
    if (!need(4)) return;
    const int a = args[0], b = args[1], n = args[2];
    const avr_cycle_count_t phase = static_cast<avr_cycle_count_t>(args[3]) * (kHz / 1000000);
    // Pin levels per phase from rest (both open, high): the leading pin closes first.
    const int lead = n >= 0 ? a : b, lag = n >= 0 ? b : a;
    const int phases = 4 * std::abs(n);
    auto step = std::make_shared<int>(0);
    auto next = std::make_shared<avr_cycle_count_t>(g.avr->cycle);
    pending = [=] {
      while (*step < phases && g.avr->cycle >= *next) {
        const int s = *step % 4;  // 0: lead low, 1: lag low, 2: lead high, 3: lag high
        const int pin = (s == 0 || s == 2) ? lead : lag;
        const int level = s < 2 ? 0 : 1;
        drive(pin, level);
        ++*step;
        *next += phase;
      }
      if (*step < phases || g.avr->cycle < *next) return false;
      say("ok");
      return true;
    };
    return;
  }
  if (cmd == "servo") return say("ok " + std::to_string(g.servo_us) + " " + std::to_string(g.servo_pulses));
  if (cmd == "steps") return say("ok " + std::to_string(g.steps));
  if (cmd == "idle") {
    if (!need(1)) return;
    const avr_cycle_count_t quiet = static_cast<avr_cycle_count_t>(args[0]) * kCyclesPerMs;
    const double give_up = ms() + 60000;
    pending = [quiet, give_up] {
      if (g.avr->cycle - g.last_step < quiet && ms() < give_up) return false;
      say(ms() < give_up ? "ok " + std::to_string(g.steps) : "err still stepping after 60 s");
      return true;
    };
    return;
  }
  if (cmd == "pwm") {
    const double duty = g.pwm_period_us > 0 ? g.pwm_high_us / g.pwm_period_us : static_cast<double>(g.level(g.pwm_pin));
    return say("ok " + std::to_string(duty) + " " + std::to_string(g.pwm_high_us) + " " + std::to_string(g.pwm_period_us));
  }
  if (cmd == "level") {
    if (!need(1)) return;
    return say("ok " + std::to_string(g.level(args[0])));
  }
  if (cmd == "max7219") {
    const int m = args.empty() ? 0 : args[0];
    const auto& r = g.max_regs[m];
    std::string s = "ok";
    for (int d = 7; d >= 0; --d) s += " " + std::to_string(r[static_cast<std::size_t>(d + 1)]);
    return say(s + " " + std::to_string(r[10]) + " " + std::to_string(r[12]));
  }
  if (cmd == "lcd") {
    const int offsets[4] = {0x00, 0x40, g.lcd_cols, 0x40 + g.lcd_cols};
    std::string s = "ok |";
    for (int row = 0; row < g.lcd_rows && row < 4; ++row) {
      for (int c = 0; c < g.lcd_cols; ++c) {
        const char ch = g.ddram[static_cast<std::size_t>((offsets[row] + c) & 0x7F)];
        s += (ch >= 0x20 && ch < 0x7F) ? ch : '?';
      }
      s += "|";
    }
    return say(s);
  }
  if (cmd == "reset") {
    g.reset_pending = true;
    return say("ok");
  }
  if (cmd == "unplug") {
    close_pty();
    return say("ok");
  }
  if (cmd == "replug") {
    if (!open_pty()) return say("err cannot make a pty");
    g.reset_pending = true;  // power-up
    return say("ok");
  }
  if (cmd == "mute") {
    if (!need(1)) return;
    g.mute = args[0] != 0;
    return say("ok");
  }
  if (cmd == "stats") return say("ok " + std::to_string(g.opens) + " " + std::to_string(g.boots));
  if (cmd == "garbage") {
    std::string out;
    const std::string text = line.size() > 8 ? line.substr(8) : std::string();
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\\' && i + 1 < text.size()) {
        const char e = text[++i];
        if (e == 'r') out += '\r';
        else if (e == 'n') out += '\n';
        else if (e == 'x' && i + 2 < text.size()) out += static_cast<char>(std::strtol(text.substr(i + 1, 2).c_str(), nullptr, 16)), i += 2;
        else out += e;
      } else {
        out += text[i];
      }
    }
    if (g.master >= 0 && g.open) [[maybe_unused]] ssize_t n = ::write(g.master, out.data(), out.size());
    return say("ok " + std::to_string(out.size()));
  }
  if (cmd == "time") return say("ok " + std::to_string(static_cast<long>(ms())));
  if (cmd == "quit") {
    close_pty();
    std::exit(0);
  }
  say("err unknown command '" + cmd + "'");
}

std::string stdin_buf;
void poll_stdin() {
  if (pending) return;  // one command at a time
  pollfd p{0, POLLIN, 0};
  if (::poll(&p, 1, 0) <= 0) return;
  if (p.revents & (POLLHUP | POLLERR) && !(p.revents & POLLIN)) {
    close_pty();
    std::exit(0);
  }
  char buf[512];
  const ssize_t n = ::read(0, buf, sizeof buf);
  if (n <= 0) {
    close_pty();
    std::exit(0);  // the test went away
  }
  stdin_buf.append(buf, static_cast<std::size_t>(n));
}

void run_commands() {
  while (!pending) {
    const auto nl = stdin_buf.find('\n');
    if (nl == std::string::npos) return;
    const std::string line = stdin_buf.substr(0, nl);
    stdin_buf.erase(0, nl + 1);
    command(line);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string elf;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    const auto n = numbers(v);
    if (k == "--elf") elf = v;
    else if (k == "--link") g.link = v;
    else if (k == "--max7219" && n.size() == 3) g.max_din = n[0], g.max_clk = n[1], g.max_cs = n[2];
    else if (k == "--lcd" && n.size() == 3) g.lcd_addr = n[0], g.lcd_cols = n[1], g.lcd_rows = n[2];
    else if (k == "--stepper" && n.size() == 4) g.stepper = n;
    else if (k == "--servo" && n.size() == 1) g.servo_pin = n[0];
    else if (k == "--pwm" && n.size() == 1) g.pwm_pin = n[0];
    else {
      std::fprintf(stderr, "mf_board_sim: unknown or malformed argument %s %s\n", k.c_str(), v.c_str());
      return 2;
    }
  }
  if (elf.empty() || g.link.empty()) {
    std::fprintf(stderr, "usage: mf_board_sim --elf FIRMWARE.elf --link PATH [watchers]\n");
    return 2;
  }
  elf_firmware_t f{};
  if (elf_read_firmware(elf.c_str(), &f) != 0) {
    std::fprintf(stderr, "mf_board_sim: cannot read %s\n", elf.c_str());
    return 2;
  }
  g.avr = avr_make_mcu_by_name("atmega2560");
  if (!g.avr) return 2;
  avr_init(g.avr);
  f.frequency = kHz;
  avr_load_firmware(g.avr, &f);
  g.avr->frequency = kHz;
  g.avr->vcc = g.avr->avcc = g.avr->aref = 5000;
  g.avr->log = 0;

  // UART0 <-> the pty.
  uint32_t flags = 0;
  avr_ioctl(g.avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);  // no stdio echo
  g.uart_in = avr_io_getirq(g.avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
  avr_irq_register_notify(avr_io_getirq(g.avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), on_uart_out, nullptr);
  avr_irq_register_notify(avr_io_getirq(g.avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON), on_xon, nullptr);
  avr_irq_register_notify(avr_io_getirq(g.avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF), on_xoff, nullptr);
  // Output pins watched.
  std::vector<int> watched = g.stepper;
  for (int p : {g.max_din, g.max_clk, g.max_cs, g.servo_pin, g.pwm_pin})
    if (p >= 0) watched.push_back(p);
  for (int p : watched)
    if (p >= 0 && p < 70) avr_irq_register_notify(g.pin_irq(p), on_pin, reinterpret_cast<void*>(static_cast<intptr_t>(p)));
  // I2C: the LCD's expander answers at its address.
  if (g.lcd_addr >= 0) {
    static const char* names[] = {"twi.ack"};
    g.twi_ack = avr_alloc_irq(&g.avr->irq_pool, 0, 1, names);
    avr_connect_irq(g.twi_ack, avr_io_getirq(g.avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT));
    avr_irq_register_notify(avr_io_getirq(g.avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT), on_twi, nullptr);
    g.ddram.fill(' ');
  }
  if (!open_pty()) {
    std::fprintf(stderr, "mf_board_sim: cannot create the pty or the link %s\n", g.link.c_str());
    return 2;
  }
  drive_inputs();
  say("ready " + g.link);

  avr_cycle_count_t next_poll = 0;
  for (;;) {
    const int state = avr_run(g.avr);
    if (state == cpu_Done || state == cpu_Crashed) {
      say("err the AVR stopped (state " + std::to_string(state) + ") at " + std::to_string(ms()) + " ms");
      reset_board();
    }
    if (g.avr->cycle < next_poll) {
      if (!g.rx.empty() && !g.xoff) feed_uart();
      continue;
    }
    next_poll = g.avr->cycle + kCyclesPerMs / 4;  // every 250 us of simulated time
    // A reset between instructions (never from inside a callback: that crashed simavr).
    if (g.reset_pending) {
      g.reset_pending = false;
      reset_board();
    }
    poll_pty();
    feed_uart();
    poll_stdin();
    run_commands();
    if (pending && pending()) {
      pending = nullptr;
      run_commands();
    }
  }
}
