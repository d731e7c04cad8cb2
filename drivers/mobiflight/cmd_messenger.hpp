#pragma once
// CmdMessenger framing, as the MobiFlight firmware speaks it at 115200 baud:
//   ID,ARG,ARG;        fields separated by ',', a command ended by ';'
//   /X                 the escape: X is literal (a ',' or ';' or '/' inside an argument)
// The board ends every command it sends with "\r\n" after the ';'.
//
// Decoder: bytes from the board -> messages. It takes arbitrary bytes (a fuzz target feeds it
// anything): a message's leading CR/LF is dropped; a message whose id is not a decimal number
// 0..255, or that holds control bytes or bytes above 0x7E, is malformed; one longer than
// `max_length` is overlong and skipped up to its ';'. Each dropped message is reported once,
// with the reason. Allocation: the message's fields are reused from one message to the next.
//
// CommandBuilder: a command from the host, appended to a string. Arguments are numbers or
// text; text is escaped only where the firmware unescapes it (the LCD text), since the other
// handlers read the '/' as part of the value: callers give those texts without ',', ';', '/'.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace pb::mobiflight {

inline constexpr char kFieldSeparator = ',';
inline constexpr char kCommandSeparator = ';';
inline constexpr char kEscape = '/';

struct Message {
  int id = 0;
  std::vector<std::string> args;  // unescaped
};

enum class DropReason : std::uint8_t { malformed, overlong };
const char* to_string(DropReason r);

class Decoder {
 public:
  // The longest message taken (the reply to kGetConfig is the longest the board sends: its
  // whole config, up to 1496 characters on a Mega).
  static constexpr std::size_t kDefaultMaxLength = 2048;
  explicit Decoder(std::size_t max_length = kDefaultMaxLength) : max_length_(max_length) {}

  using OnMessage = std::function<void(const Message&)>;
  using OnDrop = std::function<void(DropReason, std::string_view what)>;  // `what`: the start of it
  void feed(std::span<const std::uint8_t> bytes, const OnMessage& on_message, const OnDrop& on_drop = {});
  // Forgets a message in progress (the port was reopened: what came before is another story).
  void reset();

  std::uint64_t messages() const { return messages_; }
  std::uint64_t dropped() const { return dropped_; }

 private:
  void end_message(const OnMessage& on_message, const OnDrop& on_drop);
  void drop(DropReason r, const OnDrop& on_drop);

  std::size_t max_length_;
  std::string raw_;           // the message so far, as received (for the drop report)
  std::vector<std::string> fields_;
  bool escaped_ = false;      // the previous byte was an unconsumed escape
  bool bad_byte_ = false;     // a control byte or a byte above 0x7E in this message
  bool overlong_ = false;     // skipping to the next ';'
  Message message_;
  std::uint64_t messages_ = 0, dropped_ = 0;
};

class CommandBuilder {
 public:
  CommandBuilder(std::string& out, int id);
  CommandBuilder& num(long long v);
  // Text as it is (the caller made sure it holds no ',', ';' or '/').
  CommandBuilder& raw(std::string_view text);
  // Text with ',', ';' and '/' escaped (for the handlers that unescape: the LCD).
  CommandBuilder& escaped(std::string_view text);
  void end();

 private:
  std::string& out_;
};

// Characters of `text` that the command would carry escaped (each costs one more byte).
std::size_t escapes_needed(std::string_view text);

}  // namespace pb::mobiflight
