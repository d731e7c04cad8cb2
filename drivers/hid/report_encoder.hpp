#pragma once
// Output and feature channel values -> report bytes. Each report keeps its last contents, so
// setting one LED leaves the others as they were; set() marks the report dirty and take_dirty()
// hands back the reports to send, each once, however many of their channels changed (writes
// coalesce per report).
//
// Values: NAME takes the normalized value (0..1 for unsigned fields, -1..1 for signed) and
// NAME.raw the logical value; both are rounded and clamped to the logical range. A 1-bit field
// (an LED) is on for a value >= 0.5.
#include <cstdint>
#include <vector>

#include "drivers/hid/channel_table.hpp"
#include "drivers/hid/report_descriptor.hpp"

namespace pb::hid {

struct OutgoingReport {
  ReportType type = ReportType::output;
  std::uint8_t id = 0;
  // As hidraw's write() and HIDIOCSFEATURE want it: the report id first, 0 when the device
  // uses no report ids, then the data.
  std::vector<std::uint8_t> bytes;
};

class ReportEncoder {
 public:
  ReportEncoder(const ReportDescriptor& d, const std::vector<ChannelDef>& channels);

  // False when `channel` is not an output or feature channel.
  bool set(std::uint32_t channel, double value);
  std::vector<OutgoingReport> take_dirty();
  // Every output/feature report with its current contents (to re-send after a reconnect).
  std::vector<OutgoingReport> all() const;

 private:
  struct Target {
    bool valid = false;
    std::uint32_t report = 0;
    std::uint32_t bit_offset = 0, bit_size = 0;
    std::int32_t logical_min = 0, logical_max = 0;
    bool is_signed = false;
    ChannelKind kind = ChannelKind::normalized;
  };
  std::vector<Target> targets_;
  std::vector<OutgoingReport> reports_;
  std::vector<std::uint8_t> dirty_;
};

}  // namespace pb::hid
