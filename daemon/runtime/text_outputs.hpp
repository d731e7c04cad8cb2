#pragma once
// The panel's text outputs (`outputs:` entries with `format:`): datarefs rendered as text
// (core/io/text_format) and written to display channels (Driver::write_text), beside the
// numeric outputs of the runtime.
//
// Freshness, as for every output: a field whose dataref is unknown or stale shows dashes as
// wide as the field ("---.---"), or the whole text is the output's `park:` text; a display
// never shows a number nobody measured. After a reload (hold_until) a display keeps what it
// shows while its values are still unknown, until they come or the grace ends (no flash of
// dashes on every reload). At stop every text output shows its park text (dashes).
// As every output: a device that is offline still gets the latest text (its driver sends it when
// it is back), and it is written again when it comes back (touch_device). Writes go out only
// when the text changes; each written device is told (Devices::written) so the runtime flushes
// it once per turn. All calls on the loop thread.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bus/dataref_bus.hpp"
#include "bus/freshness.hpp"
#include "config/panel_config.hpp"
#include "drivers/common/driver.hpp"
#include "io/piecewise_linear.hpp"

namespace pb::daemon {

class TextOutputs {
 public:
  struct Devices {
    // The runtime's index of a device by name (nullopt: it failed to build, reported there).
    std::function<std::optional<std::uint32_t>(const std::string&)> index;
    std::function<drivers::Driver*(std::uint32_t)> driver;
    std::function<void(std::uint32_t)> written;  // a write went to it this turn: flush() is due
  };

  // Binds every text output's channel; errors (a channel that shows no text) into diags.
  // `texts`: the text datarefs' values, by dataref id (the runtime's; read when rendering).
  static std::unique_ptr<TextOutputs> build(const config::PanelConfig& cfg, const DatarefTable& names,
                                            const DatarefBus& bus, const std::vector<std::string>& texts,
                                            const FreshnessTable& fresh, Devices devices, Diagnostics& diags);

  // Every dataref a text output reads (the runtime gives those no input writes to the sim).
  std::vector<DatarefId> datarefs() const;
  // Those shown as text (%s), each with the bytes its output reads over UDP (`length:`; the
  // longest when several outputs show it), and those shown as numbers.
  std::vector<std::pair<DatarefId, int>> text_datarefs() const;
  std::vector<DatarefId> number_datarefs() const;
  bool empty() const { return outputs_.empty(); }

  std::size_t size() const { return outputs_.size(); }
  // The datarefs text output `i` shows (the runtime's index of readers holds them).
  const std::vector<DatarefId>& fields(std::uint32_t i) const { return outputs_[i].fields; }
  void touch_output(std::uint32_t i);  // a value it shows, or its freshness, changed
  void touch_device(std::uint32_t d);  // the device came back: written again
  void touch_all();
  void hold_until(double t) { hold_until_ = t; }
  // Renders what was touched; writes what changed (t: now, for the reload hold).
  void update(double t);
  // At stop: every output shows its park text (each unknown field as dashes).
  void park_all();

  struct Row {
    std::string label, text;
    bool waiting = false;  // some value it reads is unknown or stale
  };
  std::vector<Row> rows() const;
  std::uint64_t writes() const { return writes_; }

 private:
  struct Output {
    const config::TextOutputSpec* spec = nullptr;
    std::uint32_t device = 0;
    drivers::ChannelId channel = 0;
    std::vector<DatarefId> fields;      // per template field
    std::optional<PiecewiseLinear> calibrate;
    std::optional<std::string> written;  // what the device was last given
    std::string shown;                   // what it should show now
    bool waiting = true;
    bool touched = true;
    bool force = false;                  // write even when unchanged (the device came back)
  };
  TextOutputs(const DatarefBus& bus, const std::vector<std::string>& texts, const FreshnessTable& fresh,
              Devices devices)
      : bus_(bus), texts_(texts), fresh_(fresh), devices_(std::move(devices)) {}
  std::string render(Output& o, bool park) const;
  void write(Output& o, const std::string& text);

  const DatarefBus& bus_;
  const std::vector<std::string>& texts_;
  const FreshnessTable& fresh_;
  Devices devices_;
  std::vector<Output> outputs_;
  bool any_touched_ = true;
  double hold_until_ = 0;
  std::uint64_t writes_ = 0;
};

}  // namespace pb::daemon
