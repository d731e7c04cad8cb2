#pragma once
// The share link: this panel's local datarefs given to the cockpit's other panels, and theirs
// taken, through an MQTT broker (Mosquitto; MQTT 3.1.1, what Home Assistant and Node-RED speak
// too). One client per panel, driven by libmosquitto on the caller's io_context: no thread of
// its own, the client's socket in the loop, keepalive from a timer, reconnect with backoff
// (250 ms doubling to 5 s) done here.
//
// On the wire (topics.hpp, payload.hpp, gives_payload.hpp): every dataref on a topic of its own,
// its value as text, retained, QoS 0; each panel's status ("online", the Last Will "offline")
// and the list of what it gives, retained, QoS 1.
//
// Freshness (the project's model: a value is unknown, fresh or stale; an output reading it parks
// unless fresh). A taken value is fresh from a message that carries it while
//   - the broker is connected, and
//   - its publisher (the panel whose gives list it) is online: a retained copy replayed when we
//     subscribe counts only if that panel is online now (a value from before its outage never
//     counts again); a value published while we listen is its publisher's sign of life. A value
//     nobody's gives list (Node-RED, Home Assistant, mosquitto_pub) counts while the broker does;
//   - with stale_after: it was confirmed (published again, same value or not) within
//     stale_after seconds. Publishers re-send every fresh given value at least every
//     stale_after/3 (one timer for all).
// The broker lost, the publisher's status going offline (its will, or its clean stop), no
// confirmation in time, or an empty payload (the publisher withdrew it): on_stale(), once per
// outage; only a new message makes it fresh again.
//
// Lifecycle (every call on the loop thread; the listener is called only from the link's own
// handlers on that loop, never from inside a call the daemon made):
//   1. construct with a validated ShareConfig, the panel's name and a listener that outlives the
//      link;
//   2. set_datarefs() any time, before or after start(): the concrete names given and taken (the
//      daemon resolves the config's patterns); slots are positions in these lists. A name in both
//      lists is only given: a panel never takes what it publishes, nor hears its own messages;
//   3. start(): nullopt, or why the link cannot run at all (a password file with a loose mode,
//      an unreadable CA file). It then connects in the background; each connection
//        a. (CONNACK) announces the gives and sends an empty payload on every given topic (which
//           deletes what an earlier run, killed before it could withdraw, left retained),
//        b. subscribes every panel's status and gives and publishes "online"; once that comes
//           back (every panel's retained status and gives have arrived before it)
//        c. sends every given value that is fresh (a retained value of ours always has our
//           "online" before it) and subscribes the takes; with their SUBACKs:
//           on_link_state(true), on_connected();
//   4. while running, publish()/publish_text() store the latest value and send what is due once
//      per loop turn, each dataref at most every min_period (a later value waits; the latest always
//      goes out last); withdraw() says a given value went stale (an empty payload, which also
//      deletes the broker's retained copy). Values keep while disconnected and go out on connect;
//   5. a lost connection makes every fresh take stale, says why (on_link_state(false, ...): once per
//      streak of failed attempts, with what to check) and retries;
//   6. stop(): "offline" published and DISCONNECT sent, the listener is not called again (it may be
//      going away). start() may be called again. Both are safe from inside a listener's callback,
//      and so is destroying the link there.
// The link never throws through the loop: errors become its state and a sentence.
//
// The process: the first link initialises libmosquitto once (mosquitto_lib_init), and sets
// SIGPIPE to SIG_IGN if it was SIG_DFL (libmosquitto writes with write(2): a broker that resets
// the connection would otherwise end the daemon).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "links/mqtt/share_config.hpp"

namespace boost::asio {
class io_context;
}

namespace pb::mqtt {

class ShareListener {
 public:
  virtual ~ShareListener() = default;
  // takes[slot] has a fresh value: it became fresh, or it changed (a confirmation of an unchanged
  // fresh value renews its freshness without a call).
  virtual void on_value(std::size_t take_slot, double value) = 0;
  // The same for a text dataref (valid for the call only).
  virtual void on_text(std::size_t /*take_slot*/, std::string_view /*text*/) {}
  // takes[slot]'s value is no longer fresh (once per outage).
  virtual void on_stale(std::size_t take_slot) = 0;
  // Connected (subscribed and announced), or not; `why` is a sentence for the log.
  virtual void on_link_state(bool connected, std::string_view why) = 0;
  // Subscribed and announced (the link has re-sent every fresh given value by then).
  virtual void on_connected() {}
  // `dataref` (one this panel gives or takes) is given by several panels, all named (sorted; this
  // panel among them if it gives it). Once per new set of panels.
  virtual void on_conflict(std::string_view /*dataref*/, const std::vector<std::string>& /*panels*/) {}
};

struct ShareCounters {
  std::uint64_t published = 0;          // value messages sent: changes, confirmations, re-sends, withdrawals
  std::uint64_t confirmations = 0;      //   of them: unchanged values re-sent for stale_after
  std::uint64_t withdrawals = 0;        //   of them: empty payloads (a value gone, a leftover cleared)
  std::uint64_t coalesced = 0;          // publish() calls whose value a later one replaced before it went out
  std::uint64_t received = 0;           // value messages accepted for a take
  std::uint64_t refused_malformed = 0;  // payloads that are not a value (or a status, or a gives list)
  std::uint64_t refused_oversized = 0;  // payloads above payload.hpp's limits
  std::uint64_t ignored = 0;            // retained values of a publisher that is offline; foreign topics
  std::uint64_t stale_events = 0;       // on_stale() calls
  std::uint64_t connects = 0;           // connections the broker accepted
  std::uint64_t reconnects = 0;         //   of them after the first
  std::uint64_t connect_failures = 0;   // attempts that ended before the broker accepted (refused, DNS, TLS, ...)
};

enum class ValueKind : std::uint8_t { number, text };

// A dataref given or taken, by its concrete name; a text dataref travels as its text.
struct SharedDataref {
  SharedDataref(std::string n, ValueKind k = ValueKind::number) : name(std::move(n)), kind(k) {}
  SharedDataref(const char* n, ValueKind k = ValueKind::number) : name(n), kind(k) {}
  std::string name;
  ValueKind kind = ValueKind::number;
};
// Number datarefs by name (what most panels share).
std::vector<SharedDataref> number_datarefs(const std::vector<std::string>& names);

struct TakeInfo {
  std::string publisher;  // the panel whose gives list it ("a, b" if several); "": nobody announces it
  bool fresh = false;
  double value = 0;       // the last value it carried (a number dataref)
  std::string text;       // ... or text
};

class MqttLink {
 public:
  MqttLink(boost::asio::io_context& loop, ShareConfig config, std::string panel, ShareListener& listener);
  ~MqttLink();  // stop()s
  MqttLink(const MqttLink&) = delete;
  MqttLink& operator=(const MqttLink&) = delete;

  // Returns the names left out and why ("NAME: why"); their slots stay (and carry nothing).
  std::vector<std::string> set_datarefs(std::vector<SharedDataref> gives, std::vector<SharedDataref> takes);

  // False (nothing stored) for a slot out of range or left out, a value that is not finite, or a
  // text that cannot travel (empty: an empty payload means withdrawn; not UTF-8; above 1024 bytes).
  bool publish(std::size_t give_slot, double value);
  bool publish_text(std::size_t give_slot, std::string_view text);
  void withdraw(std::size_t give_slot);

  std::optional<std::string> start();
  void stop();

  bool connected() const;
  // "connected to 127.0.0.1:1883", "connecting to 127.0.0.1:1883 (retry in 2 s: Connection refused)".
  std::string state_text() const;
  ShareCounters counters() const;
  TakeInfo take_info(std::size_t take_slot) const;
  // The other panels that also give gives[slot] (a conflict), sorted.
  std::vector<std::string> also_given_by(std::size_t give_slot) const;
  const std::string& client_id() const;

 private:
  class Impl;
  // Shared with the pending asynchronous operations, which hold it weakly: a handler that
  // completes after the link was destroyed finds nothing and returns, and one that runs while the
  // listener destroys the link keeps it alive until it returns.
  std::shared_ptr<Impl> impl_;
};

}  // namespace pb::mqtt
