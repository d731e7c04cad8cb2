#include "drivers/can/can_driver.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>

#include "config/yaml_reader.hpp"
#include "drivers/can/canaerospace.hpp"
#include "drivers/common/device_lifecycle.hpp"
#include "drivers/common/pimpl_driver_calls.hpp"

namespace pb::can {

namespace asio = boost::asio;
using drivers::Clock;
using drivers::ChannelId;
using drivers::DeviceState;

namespace {

constexpr std::string_view kCasPrefix = "canaerospace.";

std::uint64_t frame_key(std::uint32_t id, bool extended) { return (std::uint64_t{extended} << 32) | id; }

Clock::duration seconds(double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }

}  // namespace

struct CanDriverImpl : std::enable_shared_from_this<CanDriverImpl> {
  struct Binding {
    bool input = true;
    bool is_cas = false;
    std::size_t frame = 0, signal = 0;      // a signal
    const cas::NamedId* named = nullptr;    // a CANaerospace id
    std::optional<double> timeout, period;
    std::optional<double> last;             // input: last delivered; output: latest written
    bool dirty = false;                     // CANaerospace output: written since the last flush
    Clock::time_point last_rx{};
    bool stale = false;
    bool deliver_next = true;               // deliver the next value even if unchanged
    std::unique_ptr<asio::steady_timer> period_timer;
  };

  std::string name;
  CanSettings settings;
  SocketOpener opener;
  std::vector<FrameCodec> codecs;
  std::vector<std::vector<std::optional<ChannelId>>> frame_inputs;  // [frame][signal]
  // The output side of each frame: its bound output signals, the pages written since the last
  // flush, and the bytes last sent per page (a page: the multiplexer value, kNoPage without).
  static constexpr std::int64_t kNoPage = -1;
  struct OutFrame {
    std::vector<ChannelId> signals;
    std::set<std::int64_t> dirty;
    std::map<std::int64_t, std::vector<std::uint8_t>> sent;
  };
  std::vector<OutFrame> out_frames;
  std::vector<Binding> bindings;
  std::vector<drivers::Sample> pending;  // the current read burst's samples (capacity kept)
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> exact_frames;  // full-mask frames
  std::vector<std::size_t> masked_frames;
  std::unordered_map<std::uint32_t, ChannelId> cas_inputs;
  cas::MessageCounter cas_counter;

  asio::io_context* loop = nullptr;
  drivers::DriverEvents* events = nullptr;
  std::optional<asio::posix::stream_descriptor> stream;
  std::optional<asio::steady_timer> stale_timer;
  bool stale_armed = false;
  bool stopped = false;
  drivers::DeviceLifecycle life;
  drivers::Counters counts;

  CanDriverImpl(std::string n, CanSettings s, SocketOpener o)
      : name(std::move(n)), settings(std::move(s)), opener(std::move(o)), life("device '" + name + "'", settings.reconnect) {
    for (const auto& f : settings.frames) {
      codecs.emplace_back(f.spec);
      frame_inputs.emplace_back(f.spec.signals.size());
      out_frames.emplace_back();
    }
    if (!opener) {
      const std::string iface = settings.interface;
      const bool fd = settings.fd;
      opener = [iface, fd](const std::vector<KernelFilter>& filters, std::string& why) {
        return open_can_socket(iface, fd, filters, why);
      };
    }
  }

  std::string valid_names(bool input) const {
    std::string out;
    for (const auto& f : settings.frames)
      for (std::size_t i = 0; i < f.spec.signals.size(); ++i)
        if ((f.uses[i].direction == SignalDirection::input) == input) out += (out.empty() ? "" : ", ") + f.spec.signals[i].name;
    if (settings.canaerospace) out += std::string(out.empty() ? "" : ", ") + "canaerospace.<name> (e.g. canaerospace.indicated_airspeed)";
    return out.empty() ? "none" : out;
  }

  drivers::BindResult bind(std::string_view channel, bool input) {
    Binding b;
    b.input = input;
    if (channel.starts_with(kCasPrefix) && settings.canaerospace) {
      const auto* named = cas::find_named(channel.substr(kCasPrefix.size()));
      if (!named) {
        std::vector<std::string> names;
        for (const auto& n : cas::named_ids()) names.emplace_back(n.name);
        return "device '" + name + "' (can): no CANaerospace id named '" + std::string(channel.substr(kCasPrefix.size())) +
               "'" + config::did_you_mean(channel.substr(kCasPrefix.size()), names);
      }
      b.is_cas = true;
      b.named = named;
      b.timeout = input ? settings.canaerospace->timeout : std::nullopt;
      b.period = input ? std::nullopt : settings.canaerospace->period;
    } else {
      const auto found = find_signal(settings, channel);
      const bool right_way = found && (settings.frames[found->first].uses[found->second].direction ==
                                       (input ? SignalDirection::input : SignalDirection::output));
      if (!right_way)
        return "device '" + name + "' (can) has no " + (input ? "input" : "output") + " channel '" + std::string(channel) +
               "'" + (found ? " (it is declared as " + std::string(input ? "an output" : "an input") + ")" : "") +
               "; " + (input ? "inputs: " : "outputs: ") + valid_names(input);
      b.frame = found->first;
      b.signal = found->second;
      const auto& use = settings.frames[b.frame].uses[b.signal];
      b.timeout = use.timeout;
      b.period = use.period;
    }
    // The same channel bound twice is the same binding.
    for (std::size_t i = 0; i < bindings.size(); ++i) {
      const auto& o = bindings[i];
      if (o.input == b.input && o.is_cas == b.is_cas && o.named == b.named && (b.is_cas || (o.frame == b.frame && o.signal == b.signal)))
        return static_cast<ChannelId>(i);
    }
    const auto id = static_cast<ChannelId>(bindings.size());
    if (input) {
      if (b.is_cas) cas_inputs[b.named->can_id] = id;
      else frame_inputs[b.frame][b.signal] = id;
    } else if (!b.is_cas) {
      out_frames[b.frame].signals.push_back(id);
    }
    bindings.push_back(std::move(b));
    return id;
  }

  std::vector<KernelFilter> filters() const {
    std::vector<KernelFilter> out;
    for (std::size_t f = 0; f < codecs.size(); ++f) {
      if (std::none_of(frame_inputs[f].begin(), frame_inputs[f].end(), [](const auto& c) { return c.has_value(); })) continue;
      const auto& spec = codecs[f].spec();
      const std::uint32_t ext = spec.id.extended ? CAN_EFF_FLAG : 0;
      out.push_back({spec.id.id | ext, settings.frames[f].mask | CAN_EFF_FLAG | CAN_RTR_FLAG});
    }
    for (const auto& [id, ch] : cas_inputs) out.push_back({id, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});
    return out;
  }

  void index_frames() {
    for (std::size_t f = 0; f < codecs.size(); ++f) {
      const auto& spec = codecs[f].spec();
      const std::uint32_t full = spec.id.extended ? CAN_EFF_MASK : CAN_SFF_MASK;
      if (settings.frames[f].mask == full) exact_frames[frame_key(spec.id.id, spec.id.extended)].push_back(f);
      else masked_frames.push_back(f);
    }
  }

  void set_state(DeviceState s, const std::string& reason) { life.set_state(s, reason); }

  void open() {
    if (stopped) return;
    std::string why;
    const int fd = opener(filters(), why);
    if (fd < 0) {
      set_state(DeviceState::offline, why);
      schedule_retry();
      return;
    }
    stream.emplace(*loop, fd);
    if (life.opened()) ++counts.reconnects;
    const auto now = Clock::now();
    for (auto& b : bindings) {
      b.last_rx = now;  // a timeout counts from the (re)open: a silent node goes stale
      b.deliver_next = true;
    }
    set_state(DeviceState::online, "open on " + settings.interface);
    resend_all();
    arm_stale(now);
    arm_read();
  }

  void schedule_retry() {
    life.retry_later(weak_from_this(), &CanDriverImpl::open);
  }

  void lost(const std::string& reason) {
    ++counts.errors;
    boost::system::error_code ignored;
    if (stream) stream->close(ignored);
    stream.reset();
    set_state(DeviceState::offline, reason);
    schedule_retry();
  }

  void arm_read() {
    stream->async_wait(asio::posix::descriptor_base::wait_read, [w = weak_from_this()](const boost::system::error_code& ec) {
      if (auto self = w.lock()) self->on_readable(ec);
    });
  }

  void on_readable(const boost::system::error_code& ec) {
    if (ec == asio::error::operation_aborted || stopped || !stream) return;
    if (ec) return lost("wait: " + ec.message());
    const auto now = Clock::now();
    // Drain what is queued, kBatch frames per recvmmsg (one syscall instead of one per frame),
    // bounded so other handlers of the loop get their turn.
    constexpr unsigned kBatch = 64;
    std::array<canfd_frame, kBatch> frames;
    std::array<iovec, kBatch> iov;
    std::array<mmsghdr, kBatch> msgs{};
    for (unsigned i = 0; i < kBatch; ++i) {
      iov[i] = {&frames[i], sizeof(canfd_frame)};
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
    }
    for (int round = 0; round < 64; ++round) {
      const int n = ::recvmmsg(stream->native_handle(), msgs.data(), kBatch, MSG_DONTWAIT, nullptr);
      if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK) break;
        if (errno == EINTR) continue;
        const int err = errno;
        flush_pending(now);
        if (!stream) return;
        return lost(std::string("read: ") + std::strerror(err));  // ENETDOWN when the link goes down
      }
      if (n == 0) return lost("socket closed");
      for (int i = 0; i < n; ++i) {
        if (msgs[i].msg_len == 0) {
          flush_pending(now);
          if (!stream) return;
          return lost("socket closed");  // the peer of a socketpair went away
        }
        handle(frames[i], msgs[i].msg_len, now);
        if (!stream) return;  // an event handler stopped us
      }
      flush_pending(now);
      if (!stream) return;  // an event handler stopped us
      if (static_cast<unsigned>(n) < kBatch) break;
    }
    arm_read();
  }

  void handle(const canfd_frame& f, std::size_t n, Clock::time_point now) {
    if ((n != CAN_MTU && n != CANFD_MTU) || f.len > kMaxPayload || (n == CAN_MTU && f.len > 8)) {
      ++counts.dropped;
      return;
    }
    if (f.can_id & CAN_ERR_FLAG) {
      flush_pending(now);  // the samples before it come first
      if (!stream) return;
      return error_frame(f);
    }
    if (f.can_id & CAN_RTR_FLAG) {
      ++counts.dropped;
      return;
    }
    const bool ext = f.can_id & CAN_EFF_FLAG;
    const std::uint32_t id = f.can_id & (ext ? CAN_EFF_MASK : CAN_SFF_MASK);
    const std::span<const std::uint8_t> payload(f.data, f.len);
    bool matched = false;
    if (auto it = exact_frames.find(frame_key(id, ext)); it != exact_frames.end())
      for (auto fi : it->second) matched |= deliver_frame(fi, payload, now);
    for (auto fi : masked_frames) {
      const auto& spec = codecs[fi].spec();
      const auto mask = settings.frames[fi].mask;
      if (spec.id.extended == ext && (id & mask) == (spec.id.id & mask)) matched |= deliver_frame(fi, payload, now);
    }
    if (!ext)
      if (auto it = cas_inputs.find(id); it != cas_inputs.end()) matched |= deliver_cas(it->second, id, payload, now);
    if (!matched) ++counts.dropped;
  }

  bool deliver_frame(std::size_t fi, std::span<const std::uint8_t> payload, Clock::time_point now) {
    if (payload.size() != codecs[fi].spec().length) return false;  // wrong length: dropped
    ++counts.samples_in;
    codecs[fi].decode(payload, [&](std::size_t si, double v) {
      if (const auto& ch = frame_inputs[fi][si]) deliver(*ch, v, now);
    });
    return true;
  }

  bool deliver_cas(ChannelId ch, std::uint32_t id, std::span<const std::uint8_t> payload, Clock::time_point now) {
    const auto d = cas::parse(id, payload);
    if (!d.message) return false;
    if (settings.canaerospace->from_node && d.message->node_id != *settings.canaerospace->from_node) return false;
    const auto v = cas::value_of(*d.message);
    if (!v) return false;
    ++counts.samples_in;
    deliver(ch, *v, now);
    return true;
  }

  void deliver(ChannelId ch, double v, Clock::time_point now) {
    auto& b = bindings[ch];
    b.last_rx = now;
    if (b.stale) {
      b.stale = false;
      arm_stale(now);
    }
    if (!b.deliver_next && b.last == v) return;
    b.last = v;
    b.deliver_next = false;
    pending.push_back({ch, v});  // delivered with the rest of the burst (flush_pending)
  }

  // A read burst is one batch (one propagation in the daemon); said before anything that is
  // not a sample (a state change, a lost link), so the order of events is kept.
  void flush_pending(Clock::time_point now) {
    if (pending.empty()) return;
    events->on_samples(pending, now);
    pending.clear();
  }

  void error_frame(const canfd_frame& f) {
    ++counts.errors;
    const auto cls = f.can_id & CAN_ERR_MASK;
    const std::uint8_t ctrl = f.len > 1 ? f.data[1] : 0;
    if (cls & CAN_ERR_BUSOFF) return set_state(DeviceState::degraded, "bus off");
    if (cls & CAN_ERR_RESTARTED) return set_state(DeviceState::online, "controller restarted");
    if (cls & CAN_ERR_CRTL) {
      if (ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) return set_state(DeviceState::degraded, "error passive");
      if (ctrl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) return set_state(DeviceState::degraded, "error warning");
      if (ctrl == CAN_ERR_CRTL_ACTIVE) return set_state(DeviceState::online, "error active again");
    }
    // Other classes (lost arbitration, protocol violations, no ack) are counted only.
  }

  // The stale timer runs only while some input with a timeout is fresh.
  void arm_stale(Clock::time_point now) {
    if (stale_armed || stopped) return;
    std::optional<Clock::time_point> next;
    for (const auto& b : bindings)
      if (b.input && b.timeout && !b.stale) {
        const auto d = b.last_rx + seconds(*b.timeout);
        if (!next || d < *next) next = d;
      }
    if (!next) return;
    stale_armed = true;
    stale_timer->expires_at(std::max(*next, now));
    stale_timer->async_wait([w = weak_from_this()](const boost::system::error_code& ec) {
      if (auto self = w.lock(); self && !ec) self->check_stale();
    });
  }

  void check_stale() {
    stale_armed = false;
    if (stopped) return;
    const auto now = Clock::now();
    for (std::size_t i = 0; i < bindings.size(); ++i) {
      auto& b = bindings[i];
      if (!b.input || !b.timeout || b.stale) continue;
      if (b.last_rx + seconds(*b.timeout) <= now) {
        b.stale = true;
        b.deliver_next = true;
        events->on_stale(static_cast<ChannelId>(i));
      }
    }
    arm_stale(now);
  }

  void send_raw(std::uint32_t can_id, std::span<const std::uint8_t> payload) {
    if (!stream) return;  // offline: the value is kept and sent on reopen
    canfd_frame f{};
    f.can_id = can_id;
    f.len = static_cast<std::uint8_t>(payload.size());
    if (!payload.empty()) std::memcpy(f.data, payload.data(), payload.size());
    const std::size_t size = (settings.fd && payload.size() > 8) ? CANFD_MTU : CAN_MTU;
    if (::write(stream->native_handle(), &f, size) == static_cast<ssize_t>(size)) ++counts.writes_out;
    else ++counts.errors;  // ENOBUFS: the tx queue is full; the next change or period re-sends
  }

  // The multiplexer page a signal is sent on (kNoPage: every page, or a frame without one).
  std::int64_t page_of(const Binding& b) const {
    const auto& mux = codecs[b.frame].spec().signals[b.signal].mux_value;
    return mux ? static_cast<std::int64_t>(*mux) : kNoPage;
  }

  // The frame's pages that carry some bound output: each multiplexed page, or kNoPage.
  std::set<std::int64_t> pages_of(std::size_t fi) const {
    std::set<std::int64_t> pages;
    for (auto ch : out_frames[fi].signals)
      if (page_of(bindings[ch]) != kNoPage) pages.insert(page_of(bindings[ch]));
    if (pages.empty() && !out_frames[fi].signals.empty()) pages.insert(kNoPage);
    return pages;
  }

  bool on_page(const Binding& b, std::int64_t page) const { return page_of(b) == kNoPage || page_of(b) == page; }

  // Every bound output signal of the page has a value: the frame may go out.
  bool complete(std::size_t fi, std::int64_t page) const {
    for (auto ch : out_frames[fi].signals)
      if (on_page(bindings[ch], page) && !bindings[ch].last) return false;
    return true;
  }

  // Composes the page from its signals' latest values (unbound signals: raw 0) and sends it
  // when its bytes differ from what was sent last (`force`: send anyway, a reopen or period).
  void send_page(std::size_t fi, std::int64_t page, bool force) {
    if (!complete(fi, page)) return;  // sent once the last of its signals has a value
    auto& codec = codecs[fi];
    codec.clear();
    for (auto ch : out_frames[fi].signals)
      if (on_page(bindings[ch], page)) codec.set(bindings[ch].signal, *bindings[ch].last);
    const auto bytes = codec.bytes();
    auto& sent = out_frames[fi].sent[page];
    if (!force && std::equal(bytes.begin(), bytes.end(), sent.begin(), sent.end())) return;
    if (!stream) return;  // offline: sent by resend_all() on reopen
    sent.assign(bytes.begin(), bytes.end());
    const auto& spec = codec.spec();
    send_raw(spec.id.id | (spec.id.extended ? CAN_EFF_FLAG : 0), bytes);
  }

  void send_cas(Binding& b) {
    const auto& c = *settings.canaerospace;
    cas::Message m{b.named->can_id, c.node_id, static_cast<std::uint8_t>(b.named->type), c.service_code,
                   cas_counter.next(b.named->can_id), cas::data_for(b.named->type, *b.last)};
    std::array<std::uint8_t, 8> bytes{};
    const auto n = cas::serialize(m, bytes);
    send_raw(b.named->can_id, std::span<const std::uint8_t>(bytes.data(), n));
  }

  void send_binding(Binding& b, bool force) {
    if (b.is_cas) {
      if (b.last && stream) send_cas(b);
    } else {
      send_page(b.frame, page_of(b), force);
    }
  }

  // After a (re)open: every complete frame once, with its latest values.
  void resend_all() {
    for (std::size_t f = 0; f < codecs.size(); ++f) {
      out_frames[f].dirty.clear();
      for (auto page : pages_of(f)) send_page(f, page, true);
    }
    for (auto& b : bindings)
      if (!b.input && b.is_cas && b.last) {
        b.dirty = false;
        send_cas(b);
      }
  }

  void write(ChannelId ch, double v) {
    if (ch >= bindings.size() || bindings[ch].input) return;
    auto& b = bindings[ch];
    const bool first = !b.last;
    if (b.is_cas) {
      b.dirty = b.dirty || b.last != v;
    } else if (page_of(b) == kNoPage) {
      for (auto page : pages_of(b.frame)) out_frames[b.frame].dirty.insert(page);  // on every page
    } else {
      out_frames[b.frame].dirty.insert(page_of(b));
    }
    b.last = v;
    if (first && b.period) arm_period(ch);
  }

  // One change set: one frame per frame id (per page) whose bytes changed, complete ones only.
  void flush() {
    for (std::size_t f = 0; f < out_frames.size(); ++f) {
      auto& of = out_frames[f];
      if (of.dirty.empty()) continue;
      for (auto it = of.dirty.begin(); it != of.dirty.end();) {
        // An incomplete page stays dirty: it goes out in the flush that completes it.
        if (!complete(f, *it)) {
          ++it;
          continue;
        }
        send_page(f, *it, false);
        it = of.dirty.erase(it);
      }
    }
    for (auto& b : bindings)
      if (b.dirty && stream) {
        b.dirty = false;
        send_cas(b);
      }
  }

  void arm_period(ChannelId ch) {
    auto& b = bindings[ch];
    if (!b.period_timer) b.period_timer = std::make_unique<asio::steady_timer>(*loop);
    b.period_timer->expires_after(seconds(*b.period));
    b.period_timer->async_wait([w = weak_from_this(), ch](const boost::system::error_code& ec) {
      auto self = w.lock();
      if (!self || ec || self->stopped) return;
      self->send_binding(self->bindings[ch], true);
      self->arm_period(ch);
    });
  }

  void stop() {
    stopped = true;
    boost::system::error_code ignored;
    life.stop();
    if (stale_timer) stale_timer->cancel();
    for (auto& b : bindings)
      if (b.period_timer) b.period_timer->cancel();
    if (stream) stream->close(ignored);
    stream.reset();
    set_state(DeviceState::offline, "stopped");
  }

  // The contract's calls (PimplDriver forwards them here).
  drivers::BindResult bind_input(std::string_view channel) { return bind(channel, true); }
  drivers::BindResult bind_output(std::string_view channel) { return bind(channel, false); }

  // Joined the loop (PimplDriver::start): the timers on it, then the first open.
  void start() {
    stale_timer.emplace(*loop);
    index_frames();
    open();
  }

  DeviceState state() const { return life.state(); }
  drivers::Counters counters() const { return counts; }

  drivers::ChannelTraits traits(std::string_view channel) const {
    drivers::ChannelTraits t;
    if (auto found = find_signal(settings, channel)) {
      const auto& s = settings.frames[found->first].spec.signals[found->second];
      t.kind = s.field.length == 1 ? drivers::ChannelTraits::Kind::binary : drivers::ChannelTraits::Kind::analog;
    }
    return t;
  }

  std::vector<drivers::ChannelInfo> channels() const {
    std::vector<drivers::ChannelInfo> out;
    for (const auto& f : settings.frames)
      for (std::size_t i = 0; i < f.spec.signals.size(); ++i) {
        const auto& s = f.spec.signals[i];
        char id[16];
        std::snprintf(id, sizeof id, f.spec.id.extended ? "0x%08X" : "0x%03X", f.spec.id.id);
        out.push_back({s.name,
                       f.uses[i].direction == SignalDirection::input ? drivers::Direction::input : drivers::Direction::output,
                       std::string("id ") + id + ", bits " + std::to_string(s.field.start_bit) + "+" +
                           std::to_string(s.field.length) + (s.field.order == ByteOrder::intel ? " intel" : " motorola")});
      }
    if (settings.canaerospace)
      for (const auto& n : cas::named_ids())
        out.push_back({std::string(kCasPrefix) + std::string(n.name), drivers::Direction::input,
                       "CANaerospace id " + std::to_string(n.can_id) + " " + cas::data_type_name(static_cast<std::uint8_t>(n.type)) +
                           " (also an output)"});
    return out;
  }
};

CanDriver::CanDriver(std::string name, CanSettings settings, SocketOpener opener)
    : PimplDriver(std::make_shared<CanDriverImpl>(std::move(name), std::move(settings), std::move(opener))) {}

std::unique_ptr<drivers::Driver> make_can_driver(std::string name, const CanSettings& settings) {
  return std::make_unique<CanDriver>(std::move(name), settings);
}

}  // namespace pb::can

template class pb::drivers::PimplDriver<pb::can::CanDriverImpl>;
