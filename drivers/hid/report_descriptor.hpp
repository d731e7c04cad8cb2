#pragma once
// The HID report descriptor, parsed (HID 1.11, section 6.2.2): which fields each input, output
// and feature report carries, at which bit, with which usages and ranges. Pure: no I/O, no
// hidapi, so the unit tests and the fuzzer link only this and the decoder.
//
// What the parser accepts and rejects (a rejected descriptor gives one message with the byte
// offset of the offending item):
//   - short and long items (long items are skipped, as the spec allows);
//   - Push/Pop of the global state (Pop without Push is an error; depth at most 32);
//   - collections must balance (End Collection without Collection, or open at the end: error);
//   - Report ID 0 is reserved (error); fields declared before the first Report ID of a
//     descriptor that uses ids would make the first byte ambiguous (error);
//   - Report Size up to 256 bits per element (the kernel's limit; fields wider than 32 bits
//     are kept but yield no channels), a report at most 16384 bytes (HID_MAX_BUFFER_SIZE);
//   - a Logical (or Physical) Maximum that is negative while the minimum is not is read as
//     unsigned, as the kernel does (many devices write 0x25 0xFF meaning 255).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace pb::hid {

enum class ReportType : std::uint8_t { input, output, feature };
const char* to_string(ReportType t);

// An extended usage: page in the high 16 bits, id in the low 16 bits.
using Usage = std::uint32_t;
constexpr Usage make_usage(std::uint16_t page, std::uint16_t id) { return (Usage(page) << 16) | id; }
constexpr std::uint16_t usage_page(Usage u) { return std::uint16_t(u >> 16); }
constexpr std::uint16_t usage_id(Usage u) { return std::uint16_t(u & 0xffff); }

namespace page {
constexpr std::uint16_t generic_desktop = 0x01, simulation = 0x02, led = 0x08, button = 0x09,
                        consumer = 0x0c, vendor_first = 0xff00;
}

// Inclusive range of usages; a single Usage item is a range of one.
struct UsageRange {
  Usage first = 0;
  Usage last = 0;
  std::uint32_t size() const { return last - first + 1; }
};

// Main item data bits (HID 1.11, 6.2.2.5).
namespace flag {
constexpr std::uint32_t constant = 1u << 0, variable = 1u << 1, relative = 1u << 2, wrap = 1u << 3,
                        nonlinear = 1u << 4, no_preferred = 1u << 5, null_state = 1u << 6,
                        volatile_ = 1u << 7, buffered_bytes = 1u << 8;
}

// One Input, Output or Feature main item: `count` elements of `bit_size` bits each.
struct ReportItem {
  ReportType type = ReportType::input;
  std::uint8_t report_id = 0;      // 0 when the descriptor uses no report ids
  std::uint32_t bit_offset = 0;    // of element 0, from the first data bit (after the id byte)
  std::uint32_t bit_size = 0;
  std::uint32_t count = 0;
  std::uint32_t flags = 0;
  std::int32_t logical_min = 0, logical_max = 0;
  std::int32_t physical_min = 0, physical_max = 0;
  std::int8_t unit_exponent = 0;
  std::uint32_t unit = 0;
  std::vector<UsageRange> usages;  // in declaration order
  int collection = -1;             // innermost enclosing collection, index into collections

  bool is_constant() const { return flags & flag::constant; }
  bool is_variable() const { return flags & flag::variable; }
  bool is_relative() const { return flags & flag::relative; }
  bool has_null_state() const { return flags & flag::null_state; }
  bool is_signed() const { return logical_min < 0; }
  std::uint32_t usage_count() const;
  // The usage of element `i` of a variable item (the last usage repeats, per the spec), or of
  // array index `i` (value - logical_min) of an array item. nullopt if there is none.
  std::optional<Usage> usage_at(std::uint32_t i) const;
};

struct Collection {
  std::uint8_t kind = 0;  // 0 physical, 1 application, 2 logical, 3 report, ...
  Usage usage = 0;
  int parent = -1;
};

struct ReportLayout {
  ReportType type = ReportType::input;
  std::uint8_t id = 0;
  std::uint32_t bits = 0;  // data bits, without the id byte
  // Bytes on the wire, with the id byte when the descriptor uses ids.
  std::size_t wire_bytes(bool ids) const { return (bits + 7) / 8 + (ids ? 1 : 0); }
};

struct ReportDescriptor {
  std::vector<ReportItem> items;
  std::vector<Collection> collections;
  std::vector<ReportLayout> reports;
  bool uses_report_ids = false;

  const ReportLayout* report(ReportType type, std::uint8_t id) const;
  // The usage of the first top-level application collection (what hidapi calls usage page and
  // usage), 0 if none.
  Usage application_usage() const;
};

struct ParseResult {
  std::optional<ReportDescriptor> descriptor;
  std::string error;        // set when descriptor is empty
  std::size_t offset = 0;   // byte offset of the item the error is about
};

ParseResult parse_report_descriptor(std::span<const std::uint8_t> bytes);

}  // namespace pb::hid
