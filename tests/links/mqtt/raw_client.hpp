#pragma once
// A plain MQTT client for the tests, beside the links under test: it publishes what a foreign
// publisher would (Node-RED, mosquitto_pub, garbage) and records what reaches the wire. Its own
// libmosquitto thread (mosquitto_loop_start); every call waits for the broker's answer.
#include <mosquitto.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace pb::mqtt::testing {

class RawClient {
 public:
  using Clock = std::chrono::steady_clock;
  struct Message {
    std::string topic, payload;
    bool retain = false;
    Clock::time_point at;
  };

  explicit RawClient(std::uint16_t port, std::string id = {}) : port_(port) {
    mosquitto_lib_init();
    id_ = id.empty() ? "raw-" + std::to_string(reinterpret_cast<std::uintptr_t>(this)) : std::move(id);
    m_ = mosquitto_new(id_.c_str(), true, this);
    mosquitto_int_option(m_, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311);
    mosquitto_connect_callback_set(m_, [](mosquitto*, void* o, int rc) {
      static_cast<RawClient*>(o)->event([&](RawClient& c) { c.connack_ = rc; });
    });
    mosquitto_subscribe_callback_set(m_, [](mosquitto*, void* o, int mid, int, const int*) {
      static_cast<RawClient*>(o)->event([&](RawClient& c) { c.acked_.insert(mid); });
    });
    mosquitto_publish_callback_set(m_, [](mosquitto*, void* o, int mid) {
      static_cast<RawClient*>(o)->event([&](RawClient& c) { c.acked_.insert(mid); });
    });
    mosquitto_message_callback_set(m_, [](mosquitto*, void* o, const mosquitto_message* msg) {
      static_cast<RawClient*>(o)->event([&](RawClient& c) {
        c.messages_.push_back({msg->topic, std::string(static_cast<const char*>(msg->payload), msg->payloadlen),
                               msg->retain, Clock::now()});
      });
    });
  }
  ~RawClient() {
    mosquitto_disconnect(m_);
    mosquitto_loop_stop(m_, true);
    mosquitto_destroy(m_);
  }
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;

  // A Last Will (before connect()).
  void will(const std::string& topic, std::string_view payload) {
    mosquitto_will_set(m_, topic.c_str(), static_cast<int>(payload.size()), payload.data(), 1, true);
  }
  bool connect() {
    if (mosquitto_connect(m_, "127.0.0.1", port_, 30) != MOSQ_ERR_SUCCESS) return false;
    if (mosquitto_loop_start(m_) != MOSQ_ERR_SUCCESS) return false;
    return wait([&] { return connack_ == 0; });
  }
  bool subscribe(const std::string& filter, int qos = 1) {
    int mid = 0;
    if (mosquitto_subscribe(m_, &mid, filter.c_str(), qos) != MOSQ_ERR_SUCCESS) return false;
    return wait([&] { return acked_.count(mid) != 0; });
  }
  bool publish(const std::string& topic, std::string_view payload, bool retain = false) {
    int mid = 0;
    if (mosquitto_publish(m_, &mid, topic.c_str(), static_cast<int>(payload.size()), payload.data(), 1, retain) !=
        MOSQ_ERR_SUCCESS)
      return false;
    return wait([&] { return acked_.count(mid) != 0; });  // PUBACK: the broker has it
  }
  // Every message the broker sent before this call has arrived (a private topic's round trip).
  bool sync() {
    const std::string topic = "sync/" + id_;
    if (!synced_ && !subscribe(topic)) return false;
    synced_ = true;
    const std::string token = std::to_string(++sync_count_);
    if (!publish(topic, token)) return false;
    return wait([&] {
      for (auto it = messages_.rbegin(); it != messages_.rend(); ++it)
        if (it->topic == topic && it->payload == token) return true;
      return false;
    });
  }

  std::vector<Message> messages() const {
    std::lock_guard<std::mutex> l(mu_);
    return messages_;
  }
  std::vector<Message> on(const std::string& topic) const {
    std::lock_guard<std::mutex> l(mu_);
    std::vector<Message> out;
    for (const auto& m : messages_)
      if (m.topic == topic) out.push_back(m);
    return out;
  }
  std::optional<Message> last(const std::string& topic) const {
    auto v = on(topic);
    if (v.empty()) return std::nullopt;
    return v.back();
  }
  // Whether `payload` has arrived on `topic` (ever).
  bool saw(const std::string& topic, std::string_view payload) const {
    std::lock_guard<std::mutex> l(mu_);
    for (const auto& m : messages_)
      if (m.topic == topic && m.payload == payload) return true;
    return false;
  }
  // Waits (generously) for `pred` over the messages so far. It blocks the test's thread: not for
  // what needs the links' loop to run (use run_until() with saw() or last() then).
  template <class Pred>
  bool wait_for(Pred pred, std::chrono::seconds limit = std::chrono::seconds(20)) {
    return wait([&] { return pred(messages_); }, limit);
  }

 private:
  template <class F>
  void event(F f) {
    {
      std::lock_guard<std::mutex> l(mu_);
      f(*this);
    }
    cv_.notify_all();
  }
  template <class Pred>
  bool wait(Pred pred, std::chrono::seconds limit = std::chrono::seconds(20)) {
    std::unique_lock<std::mutex> l(mu_);
    return cv_.wait_for(l, limit, pred);
  }

  std::uint16_t port_;
  std::string id_;
  mosquitto* m_ = nullptr;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  int connack_ = -1;
  std::set<int> acked_;
  std::vector<Message> messages_;
  bool synced_ = false;
  int sync_count_ = 0;
};

}  // namespace pb::mqtt::testing
