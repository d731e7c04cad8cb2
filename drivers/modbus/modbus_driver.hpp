#pragma once
// The Modbus driver: one device = one bus (a serial line or a TCP connection) with its units.
//
// Channels are the names in the settings' `channels:` list. Inputs are polled at their
// poll_hz, merged into as few requests as the planner allows, and delivered when their value
// changes (and again after a stale period). Outputs are written on change, at most once per
// min_period, latest value winning; after a reconnect every output is written again.
//
// State (see combine_states): offline while the bus is down or no unit answers, online when
// every unit answers, degraded otherwise (some unit offline, failing or refusing a request).
// The reason names the bus and unit. Only bound channels are polled or written.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/driver.hpp"
#include "drivers/modbus/bus_worker.hpp"
#include "drivers/modbus/settings.hpp"

namespace pb::modbus {

class ModbusDriver : public drivers::Driver {
 public:
  ModbusDriver(std::string device_name, ModbusSettings settings);
  ~ModbusDriver() override;

  drivers::BindResult bind_input(std::string_view channel) override;
  drivers::BindResult bind_output(std::string_view channel) override;
  void start(boost::asio::io_context& loop, drivers::DriverEvents& events) override;
  void write(drivers::ChannelId channel, double value) override;
  void stop() override;

  drivers::DeviceState state() const override;
  drivers::Counters counters() const override;
  std::vector<drivers::ChannelInfo> channels() const override;
  drivers::ChannelTraits traits(std::string_view channel) const override;

  // Per-unit detail for `monitor` and tests; empty before start().
  std::vector<UnitStatus> units() const;
  std::string reason() const;
  // Read requests per poll round (after start()): how well the planner merged.
  std::size_t planned_reads() const;

 private:
  struct Relay;  // what posted handlers share with the driver; outlives it if they are queued
  drivers::BindResult bind(std::string_view channel, drivers::Direction d);

  std::string name_;
  ModbusSettings settings_;
  std::vector<std::size_t> inputs_;
  std::vector<std::size_t> outputs_;
  std::vector<int> output_slot_;  // per channel: slot in outputs_, -1 if not bound as output
  std::vector<std::optional<RawValue>> early_;  // per output slot: written before start()
  WorkerCounters counters_;
  std::shared_ptr<Relay> relay_;
  std::unique_ptr<BusWorker> worker_;  // last: its thread uses the members above
};

std::unique_ptr<drivers::Driver> make_modbus_driver(std::string device_name, const ModbusSettings& settings);

}  // namespace pb::modbus
