#include "drivers/mobiflight/cmd_messenger.hpp"

#include <charconv>

namespace pb::mobiflight {

const char* to_string(DropReason r) {
  switch (r) {
    case DropReason::malformed: return "malformed";
    case DropReason::overlong: return "overlong";
  }
  return "?";
}

void Decoder::reset() {
  raw_.clear();
  fields_.clear();
  escaped_ = bad_byte_ = overlong_ = false;
}

void Decoder::feed(std::span<const std::uint8_t> bytes, const OnMessage& on_message, const OnDrop& on_drop) {
  for (const std::uint8_t b : bytes) {
    const char c = static_cast<char>(b);
    if (overlong_) {
      // Skipping: only an unescaped ';' ends it.
      if (escaped_) escaped_ = false;
      else if (c == kEscape) escaped_ = true;
      else if (c == kCommandSeparator) {
        overlong_ = false;
        raw_.clear();
        fields_.clear();
      }
      continue;
    }
    // The CR/LF the board sends after each ';' (and any blank before a message) is no part of it.
    if (raw_.empty() && !escaped_ && (c == '\r' || c == '\n' || c == ' ' || c == '\t')) continue;
    if (!escaped_ && c == kCommandSeparator) {
      end_message(on_message, on_drop);
      continue;
    }
    if (raw_.size() >= max_length_) {
      drop(DropReason::overlong, on_drop);
      overlong_ = true;
      escaped_ = c == kEscape;
      continue;
    }
    raw_ += c;
    if (b < 0x20 || b > 0x7E) bad_byte_ = true;
    if (fields_.empty()) fields_.emplace_back();
    if (escaped_) {
      escaped_ = false;
      fields_.back() += c;
    } else if (c == kEscape) {
      escaped_ = true;
    } else if (c == kFieldSeparator) {
      fields_.emplace_back();
    } else {
      fields_.back() += c;
    }
  }
}

void Decoder::drop(DropReason r, const OnDrop& on_drop) {
  ++dropped_;
  if (on_drop) on_drop(r, std::string_view(raw_).substr(0, 40));
}

void Decoder::end_message(const OnMessage& on_message, const OnDrop& on_drop) {
  escaped_ = false;
  if (raw_.empty()) return;  // a lone ';' (the tail of a message cut when the port opened)
  bool ok = !bad_byte_ && !fields_.empty();
  int id = 0;
  if (ok) {
    const std::string& f = fields_.front();
    auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), id);
    ok = !f.empty() && f.size() <= 3 && ec == std::errc() && end == f.data() + f.size() && id >= 0 && id <= 255;
  }
  if (!ok) {
    drop(DropReason::malformed, on_drop);
  } else {
    ++messages_;
    message_.id = id;
    message_.args.resize(fields_.size() - 1);
    for (std::size_t i = 1; i < fields_.size(); ++i) message_.args[i - 1].swap(fields_[i]);
    if (on_message) on_message(message_);
  }
  raw_.clear();
  fields_.clear();
  bad_byte_ = false;
}

CommandBuilder::CommandBuilder(std::string& out, int id) : out_(out) {
  char buf[12];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, id);
  out_.append(buf, end);
}

CommandBuilder& CommandBuilder::num(long long v) {
  out_ += kFieldSeparator;
  char buf[24];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out_.append(buf, end);
  return *this;
}

CommandBuilder& CommandBuilder::raw(std::string_view text) {
  out_ += kFieldSeparator;
  out_ += text;
  return *this;
}

CommandBuilder& CommandBuilder::escaped(std::string_view text) {
  out_ += kFieldSeparator;
  for (char c : text) {
    if (c == kFieldSeparator || c == kCommandSeparator || c == kEscape) out_ += kEscape;
    out_ += c;
  }
  return *this;
}

void CommandBuilder::end() { out_ += kCommandSeparator; }

std::size_t escapes_needed(std::string_view text) {
  std::size_t n = 0;
  for (char c : text) n += (c == kFieldSeparator || c == kCommandSeparator || c == kEscape) ? 1 : 0;
  return n;
}

}  // namespace pb::mobiflight
