#pragma once
// Private to pb_mqtt: MqttLink's state, shared by the files that implement it:
//   mqtt_link.cpp        lifecycle (start, stop, teardown), libmosquitto's callbacks, the facade;
//   link_connection.cpp  the connection: resolve, connect, the socket in the loop, keepalive,
//                        loss and retry;
//   link_outgoing.cpp    the gives: announcing, coalescing, confirming, withdrawing;
//   link_incoming.cpp    the takes and the other panels: messages, freshness, conflicts.
//
// The rule that keeps libmosquitto safe: inside one of its calls (loop_read, loop_write,
// loop_misc, disconnect) its callbacks may only record, publish, subscribe and call the
// listener; the client is never destroyed there (stop() moves it to dying_, torn down when the
// call has returned), and after every listener call the code checks that the link still runs
// with the same client and the same datarefs before it goes on.
#include <mosquitto.h>

#include <algorithm>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "links/mqtt/connect_failure.hpp"
#include "links/mqtt/give_pacer.hpp"
#include "links/mqtt/mqtt_link.hpp"
#include "links/mqtt/panel_directory.hpp"

namespace pb::mqtt {

namespace asio = boost::asio;
using Clock = std::chrono::steady_clock;

struct MosquittoDeleter {
  void operator()(mosquitto* m) const { mosquitto_destroy(m); }
};
using MosquittoPtr = std::unique_ptr<mosquitto, MosquittoDeleter>;

enum class Phase : std::uint8_t {
  stopped,      // not started, or stop()ped
  waiting,      // between two attempts (the retry timer runs)
  resolving,    // looking the broker's name up
  connecting,   // TCP (and TLS) underway, CONNECT sent; waiting for the CONNACK
  announcing,   // accepted: the gives list and empty payloads sent, every panel's status and
                // gives subscribed, "online" published; waiting for it to come back
  subscribing,  // the fresh values sent, the takes subscribed; waiting for their SUBACKs
  connected,    // subscribed and announced
};

// Lets a topic (a string_view) find its take without building a std::string per message.
struct TopicHash {
  using is_transparent = void;
  std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
};

// Exponential backoff between attempts: 250 ms, 500 ms, 1 s, ... 5 s.
class Backoff {
 public:
  Clock::duration next() {
    const auto d = next_;
    next_ = std::min<Clock::duration>(next_ * 2, std::chrono::seconds(5));
    return d;
  }
  void reset() { next_ = std::chrono::milliseconds(250); }

 private:
  Clock::duration next_ = std::chrono::milliseconds(250);
};

struct Give {
  std::string name, topic;
  ValueKind kind = ValueKind::number;
  bool valid = false;    // the name can travel (else left out: never sent)
  bool fresh = false;    // holds a value the daemon has not withdrawn
  bool current = false;  // what the broker holds from us is this state (sent on this connection)
  double value = 0;
  std::string text;
};

struct Take {
  std::string name, topic;
  ValueKind kind = ValueKind::number;
  bool listening = false;  // subscribed: valid, and not one of our own gives
  bool fresh = false;
  Clock::time_point confirmed{};  // the last message that carried its value
  double value = 0;
  std::string text;
};

class MqttLink::Impl : public std::enable_shared_from_this<Impl> {
 public:
  Impl(asio::io_context& io, ShareConfig cfg, std::string panel, ShareListener& listener);
  ~Impl();

  std::vector<std::string> set_datarefs(std::vector<SharedDataref> gives, std::vector<SharedDataref> takes);
  bool publish(std::size_t slot, double value);
  bool publish_text(std::size_t slot, std::string_view text);
  void withdraw(std::size_t slot);
  std::optional<std::string> start();
  void stop();
  bool connected() const { return phase_ == Phase::connected; }
  std::string state_text() const;
  ShareCounters counters() const { return c_; }
  TakeInfo take_info(std::size_t slot) const;
  std::vector<std::string> also_given_by(std::size_t slot) const;
  const std::string& client_id() const { return client_id_; }

  // libmosquitto's callbacks (from the trampolines in mqtt_link.cpp), only for the live client.
  bool accepts(const mosquitto* m) const { return running_ && m != nullptr && m == client_.get(); }
  void on_connack(int rc);
  void on_disconnect(int rc, int err);
  void on_subscribed(int mid);
  void on_message(const mosquitto_message& msg);
  void on_log(int level, const char* text);
  static void cb_connect(mosquitto* m, void* obj, int rc);
  static void cb_disconnect(mosquitto* m, void* obj, int rc);
  static void cb_subscribe(mosquitto* m, void* obj, int mid, int count, const int* granted);
  static void cb_message(mosquitto* m, void* obj, const mosquitto_message* msg);
  static void cb_log(mosquitto* m, void* obj, int level, const char* text);

 private:
  // Marks the time spent inside a libmosquitto call that may call back.
  struct InCall {
    explicit InCall(Impl& i) : impl(i) { ++impl.in_mosq_; }
    ~InCall() { --impl.in_mosq_; }
    Impl& impl;
  };

  bool session() const {
    return phase_ == Phase::announcing || phase_ == Phase::subscribing || phase_ == Phase::connected;
  }
  // Our "online" is out before any value of ours (announce()).
  bool announced() const { return phase_ == Phase::subscribing || phase_ == Phase::connected; }

  // ---- connection (link_connection.cpp; teardown in mqtt_link.cpp) ----
  void begin_attempt();
  void connect_to(const std::string& target);
  MosquittoPtr make_client(std::string* why);
  void on_io(bool readable);
  bool read_drain();
  void write_pending();
  void after_io(bool more_to_read = false);
  void pump();  // after the daemon's calls: write what they queued (never calls the listener)
  void arm_read();
  void arm_write();
  void handle_loss();
  void attempt_failed(const FailureFacts& facts);
  void report_failure(const Failure& f);
  void drop_client();
  void finish_teardown();
  void schedule_retry();
  void arm_misc_timer();
  void on_misc_timer();
  void note_failure(int rc, int err);
  std::string broker_text() const { return cfg_.broker.text(); }

  // ---- gives (link_outgoing.cpp) ----
  void announce();
  void send_values();
  void send_give(std::size_t slot, bool confirmation);
  bool mosq_publish(const std::string& topic, std::string_view payload, int qos, bool retain);
  void publish_gives_list();
  void publish_status(bool online);
  void mark_give(std::size_t slot);
  void schedule_flush();
  void flush();
  void arm_hold_timer();
  void arm_confirm_timer();
  void on_confirm_timer();

  // ---- takes and panels (link_incoming.cpp) ----
  void subscribe_panels();
  void announced_now();  // our "online" came back (or never will): the values, then the takes
  void subscribe_takes();
  void subscribe_topics(const std::vector<std::string>& topics, bool track);
  void unsubscribe_topics(const std::vector<std::string>& topics);
  void become_connected();
  void on_status_message(const std::string& panel, std::string_view payload, bool retained);
  void on_gives_message(const std::string& panel, std::string_view payload);
  void on_value_message(std::size_t slot, std::string_view payload, bool retained);
  void make_stale(std::size_t slot);
  void all_takes_stale();
  void arm_expiry();
  void on_expiry();
  void report_conflicts();
  void post_conflicts();
  bool unchanged(std::uint64_t datarefs_gen) const { return running_ && datarefs_gen == datarefs_gen_; }

  asio::io_context& io_;
  ShareConfig cfg_;
  std::string panel_;
  ShareListener& listener_;
  std::string client_id_, status_topic_, gives_topic_;
  std::optional<std::string> password_;

  std::vector<Give> gives_;
  std::vector<Take> takes_;
  std::unordered_map<std::string, std::size_t, TopicHash, std::equal_to<>> take_by_topic_;
  std::uint64_t datarefs_gen_ = 0;  // bumped by set_datarefs(): loops that call the listener stop
  PanelDirectory directory_;
  GivePacer pacer_;

  asio::ip::tcp::resolver resolver_;
  asio::steady_timer retry_timer_, misc_timer_, hold_timer_, confirm_timer_, expiry_timer_;

  // The connection. sock_ is a dup() of libmosquitto's socket: libmosquitto closes its own
  // descriptor whenever it likes (inside loop_read), and the loop's registration must never
  // refer to a number the kernel may already have given to someone else.
  MosquittoPtr client_;
  std::optional<asio::posix::stream_descriptor> sock_;
  MosquittoPtr dying_;        // stop()ped from inside a callback: torn down once the call returns
  bool dying_flush_ = false;  // ... after writing the "offline" and DISCONNECT it queued
  std::optional<asio::posix::stream_descriptor> dying_sock_;
  std::uint64_t gen_ = 0;  // per client: handlers of an older one do nothing

  Phase phase_ = Phase::stopped;
  bool running_ = false;
  int in_mosq_ = 0;
  bool reading_ = false, writing_ = false;
  bool lost_ = false;  // the connection ended inside a call; handled after it
  FailureFacts facts_;
  bool failing_ = false;  // a streak of failures is under way (reported once)
  Failure::Kind failing_kind_ = Failure::Kind::other;
  std::string last_reason_;  // for state_text()
  Backoff backoff_;
  Clock::time_point retry_at_{};
  Clock::time_point session_started_{};
  std::vector<std::string> endpoints_;  // what this attempt may connect to: the addresses of the name
  std::size_t endpoint_ = 0;            // the one being tried
  bool ever_connected_ = false;
  int panels_mid_ = -1;         // the SUBSCRIBE of every panel's status and gives
  std::set<int> takes_mids_;    // the takes' SUBSCRIBEs not yet acknowledged
  bool awaiting_echo_ = false;  // "online" published, not yet back
  bool echo_missing_ = false;   // it never came back (the broker's ACL?): went on without it
  bool flush_posted_ = false, conflicts_posted_ = false;
  bool hold_armed_ = false, expiry_armed_ = false;
  ShareCounters c_;
};

}  // namespace pb::mqtt
