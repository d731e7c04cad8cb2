#pragma once
// Input reports -> channel values. Built once per descriptor; decode() is allocation-free so it
// keeps up with a device sending thousands of reports a second (see bench_hid).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "drivers/hid/channel_table.hpp"
#include "drivers/hid/report_descriptor.hpp"

namespace pb::hid {

struct DecodeResult {
  bool ok = false;
  std::uint8_t report_id = 0;
  std::span<const std::uint32_t> channels;  // indexes of the channels this report carries
  // A report shorter than the descriptor says is decoded zero-filled, as the kernel's HID core
  // does for its own events: `padded` is how many bytes were missing (0 for a whole report).
  std::size_t padded = 0;
  std::string error;  // when !ok: what was wrong with the report; when padded: what was short
};

class ReportDecoder {
 public:
  ReportDecoder(const ReportDescriptor& d, const std::vector<ChannelDef>& channels);

  // `report` as hidraw delivers it: the report id first when the descriptor uses ids.
  // Allocation-free for a whole report (a short one is zero-filled in a buffer made at
  // construction, and only its message allocates).
  DecodeResult decode(std::span<const std::uint8_t> report);
  // Data bytes of input report `id` (without the id byte); 0 when the descriptor has none.
  std::size_t report_bytes(std::uint8_t id) const;
  bool uses_report_ids() const { return ids_; }
  // The ids of the descriptor's input reports (0 when it uses none).
  std::vector<std::uint8_t> report_ids() const;

  // Decode only these channels from now on (the bound ones; the default is all). Keeps a
  // device with hundreds of channels cheap when a panel uses a few.
  void set_wanted(std::span<const std::uint32_t> channels);

  double value(std::uint32_t channel) const { return values_[channel]; }
  // False while the field reports its null state (a value outside its logical range).
  bool present(std::uint32_t channel) const { return present_[channel] != 0; }

 private:
  struct Slot {
    std::uint32_t bit_offset, bit_size, count;
    std::int32_t logical_min, logical_max, physical_min, physical_max;
    double scale;  // normalization factor
    bool is_signed, relative, null_state;
    ChannelKind kind;
    std::uint32_t element;
  };
  struct Report {
    std::uint8_t id;
    std::size_t bytes;  // data bytes, without the id
    std::vector<std::uint32_t> channels;
  };
  void decode_channel(std::uint32_t c, const std::uint8_t* data, std::size_t size);

  bool ids_ = false;
  std::vector<Slot> slots_;  // one per channel (inputs only are filled in)
  std::vector<Report> reports_;
  std::vector<std::vector<std::uint32_t>> all_;  // per report: every input channel
  int by_id_[256];
  std::vector<double> values_;
  std::vector<std::uint8_t> present_;
  std::vector<std::uint8_t> padded_;  // the largest report's size: short reports zero-filled here
};

}  // namespace pb::hid
