#pragma once
// The simulated device: a real driver behind the same contract as HID, Modbus, CAN and GPIO.
// Inputs come from generators, a replay file, or tests (inject); outputs are recorded.
// Event-driven: one timer, armed for the next moment anything can change (a generator sample,
// a replay line, a fault boundary); with only static channels it never fires.
#include <boost/asio/steady_timer.hpp>
#include <cmath>
#include <map>
#include <memory>
#include <optional>

#include "drivers/common/driver.hpp"
#include "drivers/sim/output_recorder.hpp"
#include "drivers/sim/sim_settings.hpp"
#include "core/io/read_pacer.hpp"

namespace pb::sim {

struct SimContext {
  drivers::Clock::time_point epoch = drivers::Clock::now();  // t = 0 of generators, faults, records
  std::shared_ptr<OutputRecorder> recorder;                    // shared by the run's sim devices
};

struct ReplayLine {
  double t = 0;
  std::string channel;
  double value = 0;
};
// Reads a replay file; nullopt + *why on the first bad line (named by number).
std::optional<std::vector<ReplayLine>> read_replay(const std::string& path, std::string* why);

class SimDriver final : public drivers::Driver {
 public:
  SimDriver(std::string name, SimSettings settings, SimContext context);
  ~SimDriver() override;

  drivers::BindResult bind_input(std::string_view channel) override;
  drivers::BindResult bind_output(std::string_view channel) override;
  // Any channel (or one of `outputs:` when the device lists them) takes text; recorded.
  drivers::BindResult bind_text_output(std::string_view channel) override;
  void write_text(drivers::ChannelId channel, std::string_view text) override;
  std::string last_text(std::string_view channel) const;
  void start(boost::asio::io_context& loop, drivers::DriverEvents& events) override;
  void write(drivers::ChannelId channel, double value) override;
  // Recorded at once while online. Offline, the latest value per channel is kept and recorded
  // when the device is back (after the runtime's own rewrite, so an older one never lands).
  void release(drivers::ChannelId channel) override;  // recorded as {"released":true}
  void stop() override;
  drivers::DeviceState state() const override { return state_; }
  drivers::Counters counters() const override { return counters_; }
  std::vector<drivers::ChannelInfo> channels() const override;
  drivers::ChannelTraits traits(std::string_view channel) const override;

  // Test hook: a new value of an input channel, delivered at once (as a real device would).
  void inject(std::string_view channel, double value);
  // Test and bench hook: new values of several bound inputs, delivered as one batch (as one
  // HID report or CAN burst is), by the ids input_channel() gives.
  using Injection = std::pair<drivers::ChannelId, double>;
  void inject(std::span<const Injection> values);
  std::optional<drivers::ChannelId> input_channel(std::string_view name) const;
  double last_output(std::string_view channel) const;
  // Test hook: the channel has no fresh value (as a CAN signal past its timeout reports).
  void report_stale(std::string_view channel);
  // Test hook: a fault that changes no state (as a refused Modbus address or a short HID
  // report is reported).
  void report_fault(std::string_view text) {
    if (events_) events_->on_fault(text);
  }

 private:
  struct Input {
    std::string name;
    std::optional<GeneratorSpec> generator;
    double last = 0;
    bool sent = false;
    // The device's own state while offline: what a replay line or inject() set meanwhile, so
    // that on its return the channel reports what it reads now (not what it read before).
    std::optional<double> state;
    // A quiet channel (sim_generator.hpp: quiet_until): from quiet_from until quiet_until its
    // generator gives quiet_value and changes next at quiet_next, so a report in between has
    // nothing to compute for it. Kept only without faults (they change values in between).
    double quiet_from = 0, quiet_until = -1, quiet_value = 0;
    double quiet_next = 0;  // infinity: no change ahead
  };
  struct Output {
    std::string name;
    double value = std::nan("");
    bool pending = false;  // written while offline: recorded when the device is back
  };
  struct TextOutput {
    std::string name;
    std::string text;      // the last text written
    bool pending = false;  // written while offline: recorded when the device is back
  };
  double now() const;
  void tick();                                   // the timer's wake-up: sample(), then arm()
  void sample(double t);                         // the device's state at run time t, one batch
  std::optional<double> next_due(double t) const;  // the next moment after t anything changes
  void generate_into(Input& in, double t);         // its generator's value at t, emitted
  bool quiet_at(const Input& in, double t) const;  // its value at t is the one it reported
  void arm();
  void emit(Input& in, double value, double t);
  [[gnu::always_inline]] void deliver(drivers::ChannelId id, double value, double t);  // t: seconds since the epoch; per sample: inlined
  void deliver_batch();  // what deliver() collected while batching_
  drivers::Clock::time_point at(double t) const;  // run time -> clock time
  bool in_fault(FaultKind kind, const std::string& channel, double t, const FaultSpec** which = nullptr) const;
  void update_dropout(double t);
  void come_back(double t);

  std::string name_;
  SimSettings settings_;
  SimContext context_;
  std::vector<Input> inputs_;               // bound inputs, by ChannelId
  std::map<std::string, std::size_t, std::less<>> input_index_;
  std::vector<Output> outputs_;             // bound outputs, by ChannelId
  std::vector<TextOutput> text_outputs_;    // bound text outputs, by their ChannelId
  std::vector<ReplayLine> replay_;
  std::size_t replay_next_ = 0;
  std::map<std::string, double> stuck_at_;  // channel -> value held by a stuck fault
  boost::asio::io_context* loop_ = nullptr;
  drivers::DriverEvents* events_ = nullptr;
  std::unique_ptr<boost::asio::steady_timer> timer_;
  drivers::DeviceState state_ = drivers::DeviceState::offline;
  drivers::Counters counters_;
  std::shared_ptr<bool> alive_ = std::make_shared<bool>(true);
  bool batching_ = false;
  std::vector<drivers::Sample> batch_;  // reserved for every input at start(): no allocation
  double batch_t_ = 0;  // the batch's time (seconds since the epoch)
  ReadPacer pacer_{0};      // read_every_ms (the HID key's twin)
  bool sampled_ = false;    // sample() has run: catching up starts from last_sample_
  double last_sample_ = 0;
  static constexpr int kMaxCatchUp = 63;  // what hidraw keeps unread
};

}  // namespace pb::sim
