#include "drivers/hid/hid_driver.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <set>
#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>
#include <optional>

#include "drivers/common/device_lifecycle.hpp"
#include "drivers/common/pimpl_driver_calls.hpp"
#include "drivers/hid/channel_listing.hpp"
#include "drivers/hid/channel_table.hpp"
#include "drivers/hid/hid_enumeration.hpp"
#include "drivers/hid/hidraw_node.hpp"
#include "drivers/hid/report_decoder.hpp"
#include "drivers/hid/report_encoder.hpp"
#include "drivers/hid/udev_monitor.hpp"
#include "core/io/read_pacer.hpp"

namespace pb::hid {

using drivers::BindResult;
using drivers::ChannelId;
using drivers::DeviceState;

struct HidDriverImpl : std::enable_shared_from_this<HidDriverImpl> {
  struct Binding {
    std::string name;
    bool input = true;
    int device_channel = -1;  // index into channels, -1 while unknown
    bool has_value = false;   // an output value waiting to be (re)sent
    double value = 0;         // inputs: last delivered; outputs: latest written
    bool delivered = false;   // inputs: sent since the last (re)connect
  };

  HidDriverImpl(std::string n, HidSettings s)
      : name(std::move(n)), settings(std::move(s)), life("device '" + name + "'", settings.reconnect) {}

  // --- configuration -------------------------------------------------------------------------
  BindResult bind(std::string_view channel, bool input) {
    for (std::size_t i = 0; i < bindings.size(); ++i)
      if (bindings[i].name == channel && bindings[i].input == input) return ChannelId(i);
    std::string error;
    if (!have_device_description(error)) {
      if (!plausible_channel_name(channel))
        return "device '" + name + "': '" + std::string(channel) + "' is not a HID channel name; valid forms: " +
               "axis.X axis.Y axis.Z axis.RX axis.RY axis.RZ slider.N dial.N wheel.N hat.N button.N led.N sim.NAME "
               "usage.0xPPPP.0xUUUU (each with .raw for the logical value; feature. prefix for feature reports)";
    } else if (find_channel(chans, channel, input) < 0) {
      return "device '" + name + "' (" + describe(settings.match) + ") has no " + (input ? "input" : "output") +
             " channel '" + std::string(channel) + "'; valid: " + describe_channels(*descriptor, input);
    }
    Binding b;
    b.name = std::string(channel);
    b.input = input;
    bindings.push_back(std::move(b));
    if (decoder) take_binding(bindings.size() - 1);
    return ChannelId(bindings.size() - 1);
  }

  // A binding made while the device is open (the console binds the channels a device lists
  // once it is online): it is decoded from the next report on, which delivers it.
  void take_binding(std::size_t i) {
    Binding& b = bindings[i];
    b.device_channel = find_channel(chans, b.name, b.input);
    b.delivered = false;
    if (!b.input || b.device_channel < 0) return;
    auto& of = binding_of[std::size_t(b.device_channel)];
    if (of.empty()) {
      std::vector<std::uint32_t> wanted;
      for (std::size_t c = 0; c < binding_of.size(); ++c)
        if (!binding_of[c].empty() || c == std::size_t(b.device_channel)) wanted.push_back(std::uint32_t(c));
      decoder->set_wanted(wanted);
    }
    of.push_back(int(i));
  }

  // Before start(): read the descriptor of a matching device, if one is plugged in, so that
  // bindings can be checked against the real channel list.
  bool have_device_description(std::string& error) {
    if (descriptor) return true;
    if (probed) return false;
    probed = true;
    auto found = find_device();
    if (!found) return false;
    int fd = open_hidraw(found->path, error);
    if (fd < 0) return false;
    HidrawInfo info;
    bool ok = read_hidraw_info(fd, info, error) && load_descriptor(info.descriptor, error);
    ::close(fd);
    return ok;
  }

  std::optional<HidDeviceInfo> find_device() {
    for (auto& d : enumerate_hid())
      if (matches(settings.match, d)) return d;
    return std::nullopt;
  }

  bool load_descriptor(const std::vector<std::uint8_t>& bytes, std::string& error) {
    auto parsed = parse_report_descriptor(bytes);
    if (!parsed.descriptor) {
      error = parsed.error;
      return false;
    }
    descriptor = std::move(*parsed.descriptor);
    chans = build_channels(*descriptor);
    return true;
  }

  // --- running ------------------------------------------------------------------------------
  void start(boost::asio::io_context& l, drivers::DriverEvents& e) {
    loop = &l;
    events = &e;
    running = true;
    life.start(l, &e);
    pace_timer.emplace(l);
    stream.emplace(l);
    std::weak_ptr<HidDriverImpl> weak = weak_from_this();
    monitor = std::make_unique<UdevMonitor>(l, [weak](const std::string& action, const std::string& node) {
      if (auto self = weak.lock()) self->on_uevent(action, node);
    });
    if (!try_open()) schedule_retry();
  }

  void on_uevent(const std::string& action, const std::string& node) {
    if (!running) return;
    if (action == "add" && life.state() == DeviceState::offline) {
      if (!try_open()) schedule_retry();
    } else if (action == "remove" && life.state() != DeviceState::offline && node == current_path) {
      go_offline("unplugged (" + node + " removed)");
    }
  }

  bool try_open() {
    auto found = find_device();
    if (!found) {
      set_offline_reason("no device matches " + describe(settings.match));
      return false;
    }
    std::string error;
    int fd = open_hidraw(found->path, error);
    if (fd < 0) {
      set_offline_reason(error);
      return false;
    }
    HidrawInfo info;
    if (!read_hidraw_info(fd, info, error) || !load_descriptor(info.descriptor, error)) {
      ::close(fd);
      set_offline_reason(found->path + ": " + error);
      return false;
    }
    decoder.emplace(*descriptor, chans);
    encoder.emplace(*descriptor, chans);
    std::vector<std::string> missing;
    std::vector<std::uint32_t> wanted;
    binding_of.assign(chans.size(), {});
    for (std::size_t i = 0; i < bindings.size(); ++i) {
      Binding& b = bindings[i];
      b.device_channel = find_channel(chans, b.name, b.input);
      if (b.input && b.device_channel >= 0) {
        // Two names of one channel (usage.X.1 is usage.X) are two bindings fed by one field.
        auto& of = binding_of[std::size_t(b.device_channel)];
        if (of.empty()) wanted.push_back(std::uint32_t(b.device_channel));
        of.push_back(int(i));
      }
      b.delivered = false;
      if (b.device_channel < 0) missing.push_back(b.name);
      if (!b.input && b.has_value && b.device_channel >= 0) encoder->set(std::uint32_t(b.device_channel), b.value);
    }
    decoder->set_wanted(wanted);
    stream->assign(fd);
    ++opened;
    pacer = ReadPacer(std::chrono::duration<double>(settings.read_every).count());
    current_path = found->path;
    if (life.opened()) ++counts.reconnects;
    if (missing.empty()) {
      set_state(DeviceState::online, found->path + " (" + (info.name.empty() ? found->name : info.name) + ")");
    } else {
      std::string list;
      for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
      set_state(DeviceState::degraded, found->path + " has no channel " + list + "; valid inputs: " +
                                           describe_channels(*descriptor, true) + "; valid outputs: " +
                                           describe_channels(*descriptor, false));
    }
    flush();
    read_current_reports();
    read();
    return true;
  }

  // Every input report once, asked for (GET_REPORT): a device with idle rate 0 (most USB
  // joysticks) sends a report only when something moves, so without this a throttle at rest
  // would never be measured, and never sent to the sim. A device that refuses is read from
  // its first report instead (said once in the log).
  void read_current_reports() {
    const auto t = drivers::Clock::now();
    for (auto id : decoder->report_ids()) {
      std::vector<std::uint8_t> report;
      int err = 0;
      std::string why;
      if (!get_input_report(stream->native_handle(), id, decoder->uses_report_ids(), decoder->report_bytes(id), report,
                            err))
        why = std::string("HIDIOCGINPUT: ") + std::strerror(err);
      else if (decoder->uses_report_ids() && (report.empty() || report[0] != id))
        // A gadget that answers every GET_REPORT with zeros, say: not the report asked for.
        why = "it answered with report " + std::to_string(report.empty() ? 0 : report[0]);
      if (!why.empty()) {
        if (!said_no_get_report) {
          said_no_get_report = true;
          fault(current_path + " does not answer GET_REPORT for input report " + std::to_string(id) + " (" + why +
                "): its inputs are known from the first report it sends (a lever at rest on a device that "
                "sends reports only on change stays unknown until it moves)");
        }
        return;  // one refusal is the device's answer for all: do not wait on each
      }
      take_report(report, t);
    }
  }

  void fault(const std::string& text) {
    if (events) events->on_fault(text);
  }

  void read() {
    stream->async_wait(boost::asio::posix::descriptor_base::wait_read,
                       [weak = weak_from_this()](const boost::system::error_code& ec) {
                         auto self = weak.lock();
                         if (!self || ec == boost::asio::error::operation_aborted) return;
                         self->on_readable(ec);
                       });
  }

  void on_readable(const boost::system::error_code& ec) {
    if (!running || !stream->is_open()) return;
    if (ec) return go_offline("read from " + current_path + " failed: " + ec.message());
    // read_every_ms: a stream that paused for less than the interval and resumed waits for the
    // rest of it; anything else is read now. Without the key, no clock read here.
    if (pacer.interval() > 0) {
      const double t = seconds_now();
      const double at = pacer.drain_at(t);
      if (at > t) return drain_later(at - t);
    }
    drain();
  }

  // Every report waiting, one read() each (hidraw gives one report per read), up to a bound so
  // other handlers get their turn. hidraw keeps 63 unread reports per reader and drops newer
  // ones while full: a wakeup that found that many (the loop was busy while the device sent a
  // storm) may have lost the newest, so the device is asked for its current reports once they
  // are all read (GET_REPORT, as at open); a lever that stopped inside the storm would
  // otherwise read where its 63rd report left it until it moves again.
  void drain() {
    ++counts.reads;
    std::size_t got = 0;
    bool drained = false;
    for (int k = 0; k < kMaxReportsPerWakeup; ++k) {
      const ssize_t n = ::read(stream->native_handle(), buffer.data(), buffer.size());
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        drained = true;
        break;
      }
      if (n <= 0)
        return go_offline("read from " + current_path + " failed: " + (n == 0 ? "end of file" : std::strerror(errno)));
      take_report(std::span<const std::uint8_t>(buffer.data(), std::size_t(n)), drivers::Clock::now());
      ++got;
      if (!running || !stream->is_open()) return;
    }
    if (drained && got >= kHidrawKept) read_current_reports();
    // read_every_ms: a device that sent something is likely streaming, so it is read again an
    // interval from now without waiting on its descriptor (one wake-up per interval, not two);
    // a drain that found nothing goes back to waiting, so a quiet device costs no wake-ups.
    if (got > 0 && pacer.interval() > 0) {
      pacer.drained(seconds_now());
      return drain_later(pacer.interval());
    }
    read();
  }

  void drain_later(double seconds) {
    pace_timer->expires_after(std::chrono::duration_cast<drivers::Clock::duration>(std::chrono::duration<double>(seconds)));
    pace_timer->async_wait([weak = weak_from_this(), opened = opened](const boost::system::error_code& ec) {
      auto self = weak.lock();
      // `opened`: a wait armed for a node that was closed since must not read its successor.
      if (!self || ec || !self->running || self->opened != opened || !self->stream->is_open()) return;
      self->drain();
    });
  }

  static double seconds_now() {
    return std::chrono::duration<double>(drivers::Clock::now().time_since_epoch()).count();
  }

  void take_report(std::span<const std::uint8_t> bytes, drivers::Clock::time_point t) {
    auto r = decoder->decode(bytes);
    if (!r.ok) {
      ++counts.dropped;
      return;
    }
    if (r.padded > 0) {
      // Decoded zero-filled, as the kernel does; counted, and said once per report id.
      ++short_reports;
      ++counts.errors;
      if (report_short.insert(r.report_id).second)
        fault(current_path + ": " + r.error + ": read with the missing bytes as zero, as the kernel does " +
              "(the device's firmware sends less than its descriptor declares; later short reports are " +
              "counted, not logged)");
    }
    ++counts.samples_in;
    deliver(r.channels, t);
  }

  void deliver(std::span<const std::uint32_t> decoded, drivers::Clock::time_point t) {
    // The decoder only decodes bound channels (set_wanted), so each one maps to a binding.
    // One report is one batch: the daemon applies its channels together, then evaluates once.
    batch.clear();
    for (std::uint32_t c : decoded) {
      if (!decoder->present(c)) continue;
      const double v = decoder->value(c);
      for (int i : binding_of[c]) {
        Binding& b = bindings[std::size_t(i)];
        if (b.delivered && v == b.value) continue;
        b.value = v;
        b.delivered = true;
        batch.push_back({ChannelId(std::size_t(i)), v});
      }
    }
    if (!batch.empty()) events->on_samples(batch, t);
  }

  void go_offline(const std::string& reason) {
    close_stream();
    set_state(DeviceState::offline, reason);
    schedule_retry();
  }

  void close_stream() {
    if (pace_timer) pace_timer->cancel();
    if (stream && stream->is_open()) {
      boost::system::error_code ignored;
      stream->cancel(ignored);
      stream->close(ignored);
    }
    current_path.clear();
  }

  void schedule_retry() {
    if (!running) return;
    life.retry_later([weak = weak_from_this()] {
      auto self = weak.lock();
      // A hot-plug event may have opened it meanwhile.
      if (!self || !self->running || self->life.state() != DeviceState::offline) return;
      if (!self->try_open()) self->schedule_retry();
    });
  }

  void set_offline_reason(const std::string& reason) { life.set_state(DeviceState::offline, reason); }
  void set_state(DeviceState s, const std::string& reason) { life.set_state(s, reason); }

  void write(ChannelId id, double v) {
    if (id >= bindings.size() || bindings[id].input) {
      ++counts.errors;
      return;
    }
    Binding& b = bindings[id];
    b.value = v;
    b.has_value = true;
    if (life.state() == DeviceState::offline || b.device_channel < 0 || !encoder) return;  // kept until replug
    encoder->set(std::uint32_t(b.device_channel), v);  // sent by flush(): one report per change set
  }

  // Each output report that changed, once, whatever the number of its channels written.
  void flush() {
    if (!encoder || !stream || !stream->is_open()) return;
    for (const auto& rep : encoder->take_dirty()) {
      std::string error;
      if (send_hidraw_report(stream->native_handle(), rep.type == ReportType::feature, rep.bytes, error))
        ++counts.writes_out;
      else
        ++counts.errors;
    }
  }

  void stop() {
    if (!running) return;
    flush();
    running = false;
    life.stop();
    monitor.reset();
    close_stream();
  }

  // Not const: the first call may read the device's report descriptor (nothing is opened for it).
  std::vector<drivers::ChannelInfo> channels() {
    std::string error;
    std::vector<drivers::ChannelInfo> out;
    if (!descriptor && !have_device_description(error)) return out;
    for (const auto& c : chans)
      out.push_back({c.name, c.is_input() ? drivers::Direction::input : drivers::Direction::output, c.detail(*descriptor)});
    return out;
  }

  std::string name;
  HidSettings settings;
  std::vector<Binding> bindings;
  std::optional<ReportDescriptor> descriptor;
  std::vector<ChannelDef> chans;
  std::vector<std::vector<int>> binding_of;  // device channel -> its input bindings (two names, one field)
  std::optional<ReportDecoder> decoder;
  std::optional<ReportEncoder> encoder;
  bool probed = false;

  boost::asio::io_context* loop = nullptr;
  drivers::DriverEvents* events = nullptr;
  std::vector<drivers::Sample> batch;  // one report's changed channels (capacity kept)
  // Member order: the stream and timer go before the monitor is reset in stop(); all of them
  // need the loop alive when destroyed, which the contract guarantees (drivers die first).
  std::optional<boost::asio::posix::stream_descriptor> stream;
  std::optional<boost::asio::steady_timer> pace_timer;  // read_every_ms: the next drain
  std::unique_ptr<UdevMonitor> monitor;
  std::array<std::uint8_t, 16385> buffer{};  // the largest report hidraw delivers, plus its id
  static constexpr std::size_t kHidrawKept = 63;      // HIDRAW_BUFFER_SIZE 64, one slot always free
  static constexpr int kMaxReportsPerWakeup = 256;
  std::string current_path;
  drivers::DeviceLifecycle life;
  bool running = false;
  ReadPacer pacer{0};
  std::uint64_t opened = 0;                 // nodes opened so far (a pacing wait names its node)
  bool said_no_get_report = false;          // GET_REPORT refused: logged once per driver
  std::set<std::uint8_t> report_short;      // report ids already said to be short
  std::uint64_t short_reports = 0;
  drivers::Counters counts;

  // The driver is destroyed: stopped as by stop(), which does nothing a second time.
  void abandon() { stop(); }

  // The contract's calls (PimplDriver forwards them here).
  BindResult bind_input(std::string_view channel) { return bind(channel, true); }
  BindResult bind_output(std::string_view channel) { return bind(channel, false); }
  DeviceState state() const { return life.state(); }
  drivers::Counters counters() const { return counts; }

  drivers::ChannelTraits traits(std::string_view channel) const {
    // By the channel's name (the descriptor is not read before start()): axes and their kin are
    // ranges, buttons are bits; all of them are inputs (outputs are led.N, usages and features).
    drivers::ChannelTraits t;
    for (std::string_view p : {"axis.", "slider.", "dial.", "wheel."})
      if (channel.starts_with(p)) t.kind = drivers::ChannelTraits::Kind::analog, t.input_only = true;
    if (channel.starts_with("button.")) t.kind = drivers::ChannelTraits::Kind::binary, t.input_only = true;
    if (channel.starts_with("hat.")) t.input_only = true;
    if (channel.ends_with(".raw") && t.kind == drivers::ChannelTraits::Kind::binary) t.kind = drivers::ChannelTraits::Kind::unknown;
    return t;
  }

  bool offers(std::string_view channel, drivers::Direction direction) const {
    // The binding's own lookup (NAME.1 of a repeated usage, NAME.1.raw) on the device's table.
    return descriptor && find_channel(chans, channel, direction == drivers::Direction::input) >= 0;
  }
};

HidDriver::HidDriver(std::string name, HidSettings settings)
    : PimplDriver(std::make_shared<HidDriverImpl>(std::move(name), std::move(settings))) {}

std::uint64_t HidDriver::short_reports() const { return impl_->short_reports; }

std::string HidDriver::path() const { return impl_->current_path; }

std::unique_ptr<drivers::Driver> make_hid_driver(std::string name, const HidSettings& settings) {
  return std::make_unique<HidDriver>(std::move(name), settings);
}

}  // namespace pb::hid

template class pb::drivers::PimplDriver<pb::hid::HidDriverImpl>;
