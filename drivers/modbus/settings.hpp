#pragma once
// The typed settings of one Modbus device (one bus: a serial line or a TCP connection, with one
// or more units on it). Parsed and validated from the panel YAML by parse_modbus_settings();
// everything downstream may assume the checks listed there hold.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "drivers/common/driver.hpp"
#include "config/reconnect_setting.hpp"

namespace pb::config {
class MapReader;
struct KeyTable;
}

namespace pb::modbus {

enum class Table : std::uint8_t { coil, discrete, input, holding };
// `boolean` is the type of coil/discrete channels and of a single bit of a register.
enum class ValueType : std::uint8_t { boolean, u16, s16, u32, s32, f32, u64, s64, f64 };
// Letters name the bytes of the value, most significant first (A), in the order they travel.
// ABCD: big-endian words, most significant word first (the Modbus convention).
// CDAB: least significant word first. BADC: bytes swapped within each word. DCBA: both.
enum class WordOrder : std::uint8_t { ABCD, CDAB, BADC, DCBA };

const char* to_string(Table t);
const char* to_string(ValueType t);
const char* to_string(WordOrder o);
bool is_bit_table(Table t);

struct TcpBus {
  std::string host = "127.0.0.1";
  int port = 502;
};

struct RtuBus {
  std::string port;        // e.g. /dev/ttyUSB0
  int baud = 19200;        // the Modbus-over-serial default
  char parity = 'E';       // 'N', 'E' or 'O'; the spec's default is even
  int data_bits = 8;
  int stop_bits = 1;
  bool rs485 = false;      // TIOCSRS485 on the port (adapters whose driver supports it)
};

struct UnitSettings {
  int id = 1;
  std::string name;        // for messages; defaults to "unit <id>"
};

struct ChannelSettings {
  std::string name;
  int unit = 1;
  Table table = Table::holding;
  int address = 0;                    // 0-based protocol address
  ValueType type = ValueType::u16;
  std::optional<int> bit;             // 0..15: the channel is this bit of the register
  WordOrder word_order = WordOrder::ABCD;
  double scale = 1.0;                 // engineering value = raw * scale + offset
  double offset = 0.0;
  double poll_hz = 10.0;              // inputs only
  drivers::Direction direction = drivers::Direction::input;
  std::chrono::milliseconds min_period{0};  // outputs only: at most one write per period
};

struct ModbusSettings {
  std::variant<TcpBus, RtuBus> bus;
  std::chrono::milliseconds response_timeout{200};
  int retries = 1;                    // extra attempts for a unit that is online
  int offline_after = 3;              // consecutive failed exchanges before a unit is offline
  // An offline unit is asked again after first, doubling up to max (reconnect: in the file).
  config::Reconnect reconnect{std::chrono::milliseconds(100), std::chrono::milliseconds(5000)};
  int merge_gap_registers = 8;        // unused registers a merged read may span
  int merge_gap_bits = 64;
  int max_read_registers = 125;       // protocol limit; some devices accept fewer
  int max_read_bits = 2000;
  std::vector<UnitSettings> units;    // every unit a channel names (declared or implied)
  std::vector<ChannelSettings> channels;
};

// Registers a value of type `t` takes: 1 for bool and u16/s16, 2 for 32-bit types, 4 for
// 64-bit types (the codec's word count).
int words_of(ValueType t);
// Registers (or bits, for coil/discrete) a channel occupies: 1 for bits, else words_of(type).
int span_of(const ChannelSettings& c);
// "unit 1 holding 100 f32 CDAB" style text for channels() and messages.
std::string describe(const ChannelSettings& c);
std::string describe(const TcpBus& b);
std::string describe(const RtuBus& b);
std::string unit_name(const ModbusSettings& s, int unit);

// The keys of a `driver: modbus` device (config/section_keys.hpp).
const config::KeyTable& modbus_keys();

// Reads the device's section (the key `driver` belongs to the caller). Reports every
// problem to the reader's diagnostics at its FILE:LINE:COL; nullopt if there was any.
std::optional<ModbusSettings> parse_modbus_settings(config::MapReader& device_section);

}  // namespace pb::modbus
