#pragma once
// One running panel: devices -> inputs -> dataref bus -> animation engine -> outputs -> devices.
//
// The guarantee: an output shows its park value until every value it depends on has been
// measured since the last outage, and then moves only by its own slew. Every dataref is
// unknown, fresh or stale (core/bus/freshness.hpp); its source is the input that writes it
// (an outage: the input's device goes offline, or its channel reports stale) or the sim link
// (an outage: X-Plane goes silent). An output waits (parks, or holds with `on_stale: hold`, or
// writes nothing when it has no park value) while any dependency is not fresh.
//
// Lifecycle:
//   build()   creates the drivers (nothing opened) and binds every channel the panel names;
//             unknown channels are errors naming the device and channel (FILE:LINE:COL of the
//             reference). `check` stops here.
//   start()   opens the devices (drivers start), runs the first full evaluation: outputs
//             whose dependencies are unknown write their park value (or nothing).
//   ...       event-driven: a sample wakes its input, the bus records what changed, one
//             propagation per loop turn wakes exactly the blocks and outputs that read it. A
//             timer runs only while something is settling (smoothing, slew).
//   begin_stop() every output slews to park at its own slew (outputs with none move at once),
//             within the stop budget; then `off_when_parked` outputs are released; then the
//             callback runs and the host calls finish_stop(), which stops the drivers.
//   handover() instead of stop() on reload: the drivers stop without parking and the output
//             positions are given to the next runtime, which holds them (reload_grace) until
//             its own inputs are measured, then slews from there (no jumps).
// All calls on the loop thread.
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <functional>
#include <limits>
#include <optional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bus/dataref_bus.hpp"
#include "bus/dataref_readers.hpp"
#include "bus/freshness.hpp"
#include "config/panel_config.hpp"
#include "daemon/families/families.hpp"
#include "daemon/runtime/text_outputs.hpp"
#include "io/axis_input.hpp"
#include "io/encoder_input.hpp"
#include "io/held_command.hpp"
#include "io/input_roles.hpp"
#include "io/output_chain.hpp"
#include "io/switch_input.hpp"
#include "obj8/animation.hpp"

namespace pb::daemon {

struct ConsoleView;  // daemon/runtime/console_view.hpp

// What the sim link does for the runtime (implemented over the X-Plane UDP link).
class SimLink {
 public:
  virtual ~SimLink() = default;
  virtual void write_dataref(const std::string& name, double value) = 0;
  virtual void send_command(const std::string& command) = 0;
  // A held command (`hold: true`), begun on press and ended on release. nullopt: begun (or,
  // over a link that cannot hold one, fired once); else why not (the panel does not retry:
  // a starter must not crank by itself later).
  virtual std::optional<std::string> begin_command(const std::string& command) {
    send_command(command);
    return std::nullopt;
  }
  virtual void end_command(const std::string& /*command*/) {}
};

// What the share link does for the runtime (implemented over the MQTT link): the values of the
// local datarefs this panel gives the others, by their index in shared_gives().
class ShareSink {
 public:
  virtual ~ShareSink() = default;
  virtual void give(std::size_t give, double value) = 0;
  virtual void withdraw(std::size_t give) = 0;  // its value is no longer fresh
};

// How long, after a reload, an adopted output holds where it is while the new drivers' first
// samples arrive, before it parks like any output whose inputs are unknown.
inline constexpr double kReloadGrace = 1.0;

struct RuntimeStatus {
  std::size_t devices_online = 0, devices_total = 0, datarefs = 0;
  bool sim_live = true;
  std::string last_error;
  // One-line summary for STATUS=; `sim_link` (the link's state in words) replaces "sim stale";
  // `share_link`, the share link's, when there is one.
  std::string line(std::string_view sim_link = {}, std::string_view share_link = {}) const;
};

// A snapshot for the live view and tests.
struct RuntimeView {
  struct Row {
    std::string label;
    double a = 0, b = 0;  // inputs: raw, value; datarefs: value; blocks: angle, visible; outputs: from, device
    // inputs and datarefs: unknown/fresh/stale (an input: its dataref's); devices: online...;
    // outputs: "parked", and "lit"/"dark" for a threshold lamp (then `a` is the value compared).
    // blocks: `a` is NaN when nothing rotates.
    std::string state;
  };
  std::vector<Row> inputs, datarefs, blocks, outputs, devices;
  // Per block row: where the moving translation has put the block's origin (metres, x y z);
  // none when nothing translates.
  std::vector<std::optional<obj8::Vec3>> block_offsets;
};

class PanelRuntime {
 public:
  struct Options {
    drivers::Clock::time_point epoch = drivers::Clock::now();
    std::shared_ptr<sim::OutputRecorder> recorder;
    // What drivers keep across reloads (a stepper's position); the host owns one for its life.
    std::shared_ptr<drivers::DriverMemory> memory = std::make_shared<drivers::DriverMemory>();
    double tick_hz = 250;  // settling timer rate (smoothing, slew)
    // With a sim link, what comes from the sim is stale until its first data arrives (the
    // outputs that read it rest at park); without one, such datarefs simply read 0 (R5).
    bool sim_link = false;
    // share: { mqtt: { publish, subscribe } }: the patterns of the local datarefs this panel
    // gives the other panels, and of those it takes from them (a taken dataref is not the
    // sim's: it is unknown until the share link brings it, each its own source).
    std::vector<std::string> share_publish, share_subscribe;
  };

  // Nullptr with diags filled when the panel cannot be built.
  static std::unique_ptr<PanelRuntime> build(const config::PanelConfig& panel, boost::asio::io_context& loop,
                                             Options options, Diagnostics& diags);
  ~PanelRuntime();

  void start();
  // stop(): park at once (no slew), release, stop the drivers (tests, and a panel that never
  // started). The host uses begin_stop(): outputs slew to park within `budget` seconds (then
  // whatever is still on its way is written at park and named in the log), `off_when_parked`
  // outputs are released off_delay later, then `done` runs (on the loop) and the host calls
  // finish_stop().
  void stop();
  void begin_stop(double budget, std::function<void()> done);
  void finish_stop();
  bool stopping() const { return stopping_; }
  // Where each output's device is, by "device/channel": in `from` units and in device units.
  struct Position {
    double from = 0, device = 0;
  };
  std::map<std::string, Position> handover();
  // The device stays where it is: its position is carried in device units when the new
  // calibration can be inverted (a changed calibration then slews, it does not jump), else
  // in `from` units.
  void adopt_positions(const std::map<std::string, Position>& positions);

  void set_sim_link(SimLink* link) { link_ = link; }
  // Held commands across a reload: the previous panel held `command`; the new panel's buttons
  // that hold it keep holding it until they report a release (none begins it anew). Returns how
  // many did (0: the link should end it: the panel was reloaded without it).
  std::size_t adopt_hold(const std::string& command);
  // The link let go of every held command (a lost socket, an X-Plane restart): no button holds
  // one now, and each must be released before its next press begins it.
  void on_holds_lost();
  // The commands held now, one entry per button that holds it.
  std::vector<std::string> held_commands() const;
  // The share link: what this panel gives (local datarefs, by index) and takes (datarefs it
  // reads from other panels, by index), in id order.
  void set_share(ShareSink* share) { share_ = share; }
  const std::vector<DatarefId>& shared_gives() const { return gives_; }
  const std::vector<DatarefId>& shared_takes() const { return takes_; }
  void on_shared_value(std::size_t take, double value);
  void on_shared_stale(std::size_t take);
  // Gives the share link every fresh given value (after a reload, when it attaches).
  void send_shared_state();
  // Datarefs the panel reads that no local input writes: what the sim link subscribes (as
  // numbers; the texts are sim_texts()).
  std::vector<std::string> sim_datarefs() const;
  // The text datarefs it shows (%s: X-Plane's byte datarefs), each with the bytes to read of it
  // over UDP (one element each); on_sim_text() brings a whole one.
  struct SimText {
    std::string name;
    int length = 0;
  };
  std::vector<SimText> sim_texts() const;
  // A text dataref's value (every element of it since the last outage, over UDP; the value,
  // over the Web API). A text is fresh from then on, until the sim's next outage.
  void on_sim_text(DatarefId id, std::string_view text);
  // What brought the texts lost them (UDP went silent, the Web API's socket closed): each is
  // stale until it comes whole again.
  void on_sim_texts_outage();
  bool is_text(DatarefId id) const { return id < text_length_.size() && text_length_[id] > 0; }
  const std::string& text(DatarefId id) const { return texts_[id]; }
  std::vector<std::string> local_datarefs() const;  // written by local inputs (sent to the sim)
  // Local datarefs the sim may change too (toggles, encoders: a click in the 3-D cockpit): the
  // link subscribes them as well and on_sim_value() moves the input's state to the sim's value.
  std::vector<std::string> followed_datarefs() const;
  // How long a value sent to the sim may take to come back before a different value from the
  // sim is believed (one RREF period at 20 Hz plus the sim's frame, generously).
  static constexpr double kFollowGrace = 0.5;
  // A value from the sim (its dataref must be in sim_datarefs()).
  void on_sim_value(DatarefId id, double value);
  void on_sim_value(std::string_view name, double value);
  // The values of one X-Plane packet: applied, then evaluated and written once, at once (the
  // latency is per packet, not per frame).
  void on_sim_values(std::span<const std::pair<DatarefId, double>> values);
  // The aircraft X-Plane has loaded (its acf_ICAO), or nullopt while it is not known. With
  // `aircraft:`, the outputs whose animation changes with it rest at park until each sim value
  // they read has come again (runtime_aircraft.cpp); an aircraft the panel does not list uses
  // the default animations.
  void set_aircraft(const std::optional<std::string>& icao);
  bool follows_aircraft() const { return !panel_->aircraft.empty(); }
  void on_sim_state(bool live, std::string_view why);
  // Sends the value of every fresh local dataref to the sim (when the link becomes live, after
  // a resubscribe, an X-Plane restart, a reload). Unknown and stale ones are not sent.
  void send_local_state();
  Freshness freshness(DatarefId id) const { return fresh_.state(id); }

  RuntimeStatus status() const;
  RuntimeView view() const;
  const config::PanelConfig& panel() const { return *panel_; }
  drivers::Driver* device(std::string_view name) const;
  const DatarefBus& bus() const { return bus_; }
  const DatarefTable& names() const { return *names_; }
  double now() const;

  // The web console (daemon/runtime/console_state.cpp). bind_every_channel(), before start(): the
  // input channels the panel does not name deliver samples too (raw only, for learn), and so
  // do those a device lists only once it is online (a HID device plugged in later). Each
  // channel's changes and extremes are counted from then on (every sample, not only what a
  // push shows); learn_mark() starts the extremes again (a learn's Start).
  void bind_every_channel();
  void learn_mark();
  void console_view(ConsoleView& out) const;
  // Output test mode: the output leaves its inputs and is driven in device units (clamped to
  // its limits) until end_test(), which returns it to its live value by its slew (or to park
  // while what it reads is not fresh). begin_stop() and handover() end every test first.
  std::optional<std::string> test_output(std::size_t output, double device_value);
  void end_test(std::size_t output);
  void end_all_tests();
  bool testing(std::size_t output) const;
  // A lamp's device value when lit (its calibration of 1); nullopt for an output that is no lamp.
  std::optional<double> lamp_on_value(std::size_t output) const;
  // In the test mode: where the output's device is now becomes its zero (a stepper, through
  // Driver::set_zero); the test value is 0 from then on. Error text for any other output.
  std::optional<std::string> set_zero(std::size_t output);

  struct Device;
  struct Input;
  struct Output;
  struct Animation;

 private:
  struct Builder;  // build(), by what it builds (runtime_build.cpp)
  PanelRuntime();
  void on_sample(Device& d, drivers::ChannelId ch, double value, drivers::Clock::time_point when);
  void on_sample_at(Device& d, drivers::ChannelId ch, double value, double t);  // t: seconds since the epoch
  double seconds_since_epoch(drivers::Clock::time_point when) const;
  void on_samples(Device& d, std::span<const drivers::Sample> batch, drivers::Clock::time_point when);
  // While a batch is applied, propagation waits for its end; then it runs once, at once.
  struct Batch {
    explicit Batch(PanelRuntime& rt) : rt(rt) { ++rt.batch_depth_; }
    ~Batch() { rt.end_batch(); }
    PanelRuntime& rt;
  };
  void end_batch();
  void on_stale(Device& d, drivers::ChannelId ch);
  void on_device_state(Device& d, drivers::DeviceState s, std::string_view why);
  void on_device_fault(Device& d, std::string_view what);  // logged, and the status's last error
  void publish(Input& in, double value);
  void measured(Input& in);       // its dataref is measured now (sent to the sim when it freshens)
  void input_outage(Input& in);   // its device or channel lost it
  void on_command_sample(Input& in, const InputRoles::Step& step);  // a command button (runtime_commands.cpp)
  void hold_action(Input& in, HeldCommand::Action action);  // begins or ends its held command
  void freshened(DatarefId id);   // unknown/stale -> fresh: its outputs may leave park
  void outage_of(DatarefId id);   // fresh -> stale: its outputs park
  void follow_sim(Input& in, double value);
  void send_to_sim(Input& in);
  void wire_freshness();          // build(): sources, and which outputs read which dataref
  // Once per sample or per output on the fast path: inlined where they are called (issue 28).
  [[gnu::always_inline]] void touch(std::uint32_t output);
  [[gnu::always_inline]] void schedule_propagate();
  void post_propagate();  // schedule_propagate() outside a batch
  void propagate();
  void update_output(Output& out, double t);
  void rest_or_track(Output& out, double t);  // parks, holds or unparks by the freshness of its deps
  bool must_wait(const Output& out) const;    // stopping, its aircraft unknown, or a dep not fresh
  void rest(Output& out, double t);           // parks or holds a waiting output
  void drive(Output& out, double t);
  bool track(Output& out, double t);  // update_output() and drive() in one step, when it may
  void write(Output& out, double device_value, double t);
  void mark_written(std::uint32_t device);  // a write went to it this turn (numbers and texts alike)
  void flush_writes();  // flush() every device written since the last call
  void bind_channels_of(Device& d);  // the console: every input channel it lists (runtime_console.cpp)
  void arm_release(double at);
  void release_due(double t);
  void arm_grace(double at);
  void arm_tick();      // arms the settling timer if anything settles (scans)
  void request_tick();  // arms it unconditionally (cheap); tick() re-arms only if needed
  void tick();
  void stop_progress(double t);   // while stopping: all parked? then release, then done
  double source_value(const Output& out) const;
  void arrived_after_switch(DatarefId id);  // a sim value an output waits for since the aircraft changed
  void record_outputs(double t) const;  // the recording's header: each output's park, rate, deps
  void record_freshness(DatarefId id) const;

  boost::asio::io_context* loop_ = nullptr;
  Options options_;
  std::shared_ptr<const config::PanelConfig> panel_;
  std::shared_ptr<DatarefTable> names_;
  DatarefBus bus_;
  FreshnessTable fresh_;
  FreshnessTable::SourceId sim_source_ = FreshnessTable::kNoSource;
  FreshnessTable::SourceId text_source_ = FreshnessTable::kNoSource;  // the sim's texts
  DatarefReaders readers_;  // per dataref: the outputs that depend on it, the texts that show it
  std::vector<std::unique_ptr<Device>> devices_;
  std::vector<std::unique_ptr<Input>> inputs_;
  std::vector<std::unique_ptr<Animation>> animations_;
  // Every animation of the panel as one model (obj8::append_model) and one evaluator over it:
  // a change is one incremental pass, whatever the number of animations. The model is
  // declared first: the evaluator points into it.
  std::unique_ptr<obj8::AnimModel> model_;
  std::unique_ptr<obj8::Evaluator> evaluator_;
  std::vector<std::unique_ptr<Output>> outputs_;
  std::unique_ptr<TextOutputs> text_;  // the outputs with `format:` (daemon/runtime/text_outputs.hpp)
  std::vector<char> sim_sourced_;             // per dataref id: comes from the sim link
  std::vector<int> text_length_;              // per dataref id: a text (%s): its UDP length; 0: a number
  std::vector<std::string> texts_;            // per dataref id: a text dataref's value
  std::vector<DatarefId> used_datarefs_;      // written by an input or read by an output, in id order
  std::vector<std::uint32_t> follower_;       // per dataref id: the input that follows the sim, or kNone
  std::vector<std::vector<std::uint32_t>> outputs_of_block_;  // per block of model_
  std::vector<std::uint32_t> touched_;        // outputs to update in this propagation
  std::vector<std::uint32_t> written_devices_;  // devices written since the last flush_writes()
  std::vector<char> touched_flag_;
  std::unique_ptr<boost::asio::steady_timer> tick_timer_;
  std::unique_ptr<boost::asio::steady_timer> release_timer_;  // armed for the earliest release_at
  std::unique_ptr<boost::asio::steady_timer> grace_timer_;    // the end of kReloadGrace
  std::unique_ptr<boost::asio::steady_timer> stop_timer_;     // the stop budget
  double release_timer_at_ = 0;
  bool release_armed_ = false;
  bool propagate_posted_ = false;
  int batch_depth_ = 0;             // inside on_samples() or on_sim_values()
  bool propagate_wanted_ = false;   // something changed inside the batch
  bool tick_armed_ = false;
  bool started_ = false;
  bool adopted_ = false;   // adopt_positions() ran: a reload
  bool stopping_ = false;  // between begin_stop() and finish_stop()
  bool bind_all_ = false;  // bind_every_channel() ran: the console reads every channel
  enum class StopPhase : std::uint8_t { slewing, releasing, done } stop_phase_ = StopPhase::slewing;
  double stop_budget_ = 0, stop_deadline_ = 0;
  std::function<void()> stop_done_;
  bool sim_live_ = true;
  std::string last_error_;
  SimLink* link_ = nullptr;
  ShareSink* share_ = nullptr;
  // `aircraft:`: which entry is loaded (its index in cfg.aircraft), kAircraftUnlisted, or
  // kAircraftUnknown; per dataref, whether an output waits for its next sim value.
  static constexpr int kAircraftUnknown = -2, kAircraftUnlisted = -1;
  int aircraft_ = kAircraftUnknown;
  std::vector<char> awaiting_value_;
  std::size_t awaiting_count_ = 0;
  bool awaiting_values_ = false;  // some output waits: checked first on the sim's hot path
  std::vector<DatarefId> gives_, takes_;         // shared, by index
  std::vector<std::uint32_t> give_of_;           // per dataref id: its index in gives_, or kNone
  std::vector<FreshnessTable::SourceId> take_sources_;  // per take: a source of its own
  std::shared_ptr<bool> alive_ = std::make_shared<bool>(true);
};

inline void PanelRuntime::touch(std::uint32_t o) {
  if (touched_flag_[o]) return;
  touched_flag_[o] = 1;
  touched_.push_back(o);
}

inline void PanelRuntime::schedule_propagate() {
  if (batch_depth_ > 0) {
    propagate_wanted_ = true;  // the batch's end propagates
    return;
  }
  post_propagate();
}

}  // namespace pb::daemon
