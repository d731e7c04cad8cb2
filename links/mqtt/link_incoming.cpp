// MqttLink's takes and the other panels: subscriptions, incoming messages, freshness, conflicts.
#include <boost/asio/post.hpp>

#include "links/mqtt/gives_payload.hpp"
#include "links/mqtt/link_impl.hpp"
#include "links/mqtt/payload.hpp"
#include "links/mqtt/topics.hpp"

namespace pb::mqtt {

using boost::system::error_code;

namespace {
// Topics per SUBSCRIBE packet (a cockpit's thousand datarefs go out in a few packets).
constexpr std::size_t kTopicsPerSubscribe = 100;

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}
}  // namespace

// ---- subscriptions ----

void MqttLink::Impl::subscribe_panels() {
  // QoS 1, as they are published: the status and gives of every panel, ours included (our own
  // "online" coming back says that every retained one has arrived before it).
  const std::string status = every_panel_topic(cfg_.prefix, PanelTopic::status);
  const std::string gives = every_panel_topic(cfg_.prefix, PanelTopic::gives);
  char* subs[] = {const_cast<char*>(status.c_str()), const_cast<char*>(gives.c_str())};
  directory_.forget_others();
  int mid = -1;
  if (mosquitto_subscribe_multiple(client_.get(), &mid, 2, subs, 1, 0, nullptr) == MOSQ_ERR_SUCCESS) panels_mid_ = mid;
}

void MqttLink::Impl::on_subscribed(int mid) {
  if (mid == panels_mid_) {
    panels_mid_ = -1;
    awaiting_echo_ = true;
    publish_status(true);
    return;
  }
  if (takes_mids_.erase(mid) && takes_mids_.empty() && phase_ == Phase::subscribing) become_connected();
}

void MqttLink::Impl::announced_now() {
  awaiting_echo_ = false;
  phase_ = Phase::subscribing;
  send_values();
  subscribe_takes();
}

void MqttLink::Impl::subscribe_takes() {
  phase_ = Phase::subscribing;
  std::vector<std::string> topics;
  for (const auto& t : takes_)
    if (t.listening) topics.push_back(t.topic);
  subscribe_topics(topics, true);
  if (takes_mids_.empty()) become_connected();
}

void MqttLink::Impl::subscribe_topics(const std::vector<std::string>& topics, bool track) {
  for (std::size_t first = 0; first < topics.size(); first += kTopicsPerSubscribe) {
    std::vector<char*> subs;
    for (std::size_t i = first; i < topics.size() && i < first + kTopicsPerSubscribe; ++i)
      subs.push_back(const_cast<char*>(topics[i].c_str()));
    int mid = -1;
    // QoS 0: a value lost on the way is superseded by the next (or by its confirmation).
    if (mosquitto_subscribe_multiple(client_.get(), &mid, static_cast<int>(subs.size()), subs.data(), 0, 0, nullptr) ==
            MOSQ_ERR_SUCCESS &&
        track)
      takes_mids_.insert(mid);
  }
}

void MqttLink::Impl::unsubscribe_topics(const std::vector<std::string>& topics) {
  for (std::size_t first = 0; first < topics.size(); first += kTopicsPerSubscribe) {
    std::vector<char*> subs;
    for (std::size_t i = first; i < topics.size() && i < first + kTopicsPerSubscribe; ++i)
      subs.push_back(const_cast<char*>(topics[i].c_str()));
    mosquitto_unsubscribe_multiple(client_.get(), nullptr, static_cast<int>(subs.size()), subs.data(), nullptr);
  }
}

void MqttLink::Impl::become_connected() {
  phase_ = Phase::connected;
  failing_ = false;
  last_reason_.clear();
  listener_.on_link_state(true, "connected to " + broker_text());
  if (!running_ || phase_ != Phase::connected) return;
  listener_.on_connected();
}

// ---- messages ----

void MqttLink::Impl::on_message(const mosquitto_message& msg) {
  if (!msg.topic) return;
  const std::string_view topic(msg.topic);
  const std::string_view payload(static_cast<const char*>(msg.payload), msg.payload ? msg.payloadlen : 0);
  if (auto it = take_by_topic_.find(topic); it != take_by_topic_.end()) {
    on_value_message(it->second, payload, msg.retain);
    return;
  }
  const auto parsed = parse_topic(cfg_.prefix, topic);
  if (!parsed || parsed->kind == ParsedTopic::Kind::dataref) {
    ++c_.ignored;  // not ours to take (a wider subscription of someone's, or a foreign topic)
    return;
  }
  if (parsed->kind == ParsedTopic::Kind::panel_status)
    on_status_message(parsed->name, payload, msg.retain);
  else
    on_gives_message(parsed->name, payload);
}

void MqttLink::Impl::on_value_message(std::size_t slot, std::string_view payload, bool retained) {
  Take& t = takes_[slot];
  if (payload.empty()) {  // withdrawn by its publisher (or the retained copy deleted)
    make_stale(slot);
    return;
  }
  double number = 0;
  const Refusal r = t.kind == ValueKind::number ? parse_number_payload(payload, &number) : check_text_payload(payload);
  if (r == Refusal::oversized) {
    ++c_.refused_oversized;
    return;
  }
  if (r == Refusal::malformed) {
    ++c_.refused_malformed;
    return;
  }
  // A retained copy replayed at subscribe is from the past: it counts only while the panel that
  // gives it is online (a value published while we listen is its publisher's sign of life).
  if (retained && !directory_.publisher_online(slot)) {
    ++c_.ignored;
    return;
  }
  ++c_.received;
  t.confirmed = Clock::now();
  const bool changed = !t.fresh || (t.kind == ValueKind::number ? t.value != number : t.text != payload);
  t.fresh = true;
  if (t.kind == ValueKind::number)
    t.value = number;
  else
    t.text.assign(payload);
  arm_expiry();
  if (!changed) return;
  if (t.kind == ValueKind::number) {
    listener_.on_value(slot, number);
  } else {
    const std::string text = t.text;  // stays valid if the listener changes the lists meanwhile
    listener_.on_text(slot, text);
  }
}

void MqttLink::Impl::on_status_message(const std::string& panel, std::string_view payload, bool retained) {
  const auto online = payload.empty() ? std::optional<bool>() : parse_status_payload(payload);
  if (!payload.empty() && !online) {
    ++c_.refused_malformed;
    return;
  }
  if (panel == panel_) {
    // Our own "online" back, published after every panel's status and gives were subscribed:
    // all their retained messages came before it. Now the takes, whose retained values can be
    // judged by their publishers' status.
    if (!retained && online.value_or(false) && awaiting_echo_) {
      announced_now();
    } else if (!retained && !online.value_or(false) && phase_ == Phase::connected) {
      publish_status(true);  // someone else (a taken-over session's will) said we are gone: we are not
    }
    return;
  }
  const auto affected = directory_.set_status(panel, online);  // a copy: the listener may change the lists
  if (online.value_or(false)) return;  // back online: its values count again from their next message
  const auto gen = datarefs_gen_;
  for (std::size_t slot : affected) {
    if (!unchanged(gen)) return;
    if (takes_[slot].fresh && !directory_.publisher_online(slot)) make_stale(slot);
  }
}

void MqttLink::Impl::on_gives_message(const std::string& panel, std::string_view payload) {
  if (panel == panel_) return;  // ours: we know what we give
  auto names = parse_gives_payload(payload);
  if (!names) {
    ++(payload.size() > kMaxGivesPayload ? c_.refused_oversized : c_.refused_malformed);
    return;
  }
  directory_.set_gives(panel, *names);
  report_conflicts();
}

// ---- freshness ----

void MqttLink::Impl::make_stale(std::size_t slot) {
  Take& t = takes_[slot];
  if (!t.fresh) return;
  t.fresh = false;
  ++c_.stale_events;
  if (running_) listener_.on_stale(slot);
}

void MqttLink::Impl::all_takes_stale() {
  const auto gen = datarefs_gen_;
  for (std::size_t i = 0; i < takes_.size() && unchanged(gen); ++i) make_stale(i);
}

// One timer for all takes, at the earliest deadline of a fresh one. Armed whenever a take is
// fresh; with confirmations every stale_after/3 it wakes about every 2/3 stale_after.
void MqttLink::Impl::arm_expiry() {
  if (!cfg_.stale_after || expiry_armed_ || !running_) return;
  std::optional<Clock::time_point> earliest;
  for (const auto& t : takes_)
    if (t.fresh && (!earliest || t.confirmed < *earliest)) earliest = t.confirmed;
  if (!earliest) return;
  expiry_armed_ = true;
  expiry_timer_.expires_at(
      *earliest + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*cfg_.stale_after)));
  expiry_timer_.async_wait([w = weak_from_this()](const error_code& ec) {
    auto self = w.lock();
    if (!self || ec) return;
    self->expiry_armed_ = false;
    if (self->running_) self->on_expiry();
  });
}

void MqttLink::Impl::on_expiry() {
  const auto limit = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*cfg_.stale_after));
  const auto now = Clock::now();
  const auto gen = datarefs_gen_;
  for (std::size_t i = 0; i < takes_.size() && unchanged(gen); ++i)
    if (takes_[i].fresh && now - takes_[i].confirmed >= limit) make_stale(i);
  arm_expiry();
}

// ---- conflicts ----

void MqttLink::Impl::report_conflicts() {
  for (auto& c : directory_.take_conflicts()) {
    if (!running_) return;
    listener_.on_conflict(c.dataref, c.panels);
  }
}

void MqttLink::Impl::post_conflicts() {
  if (conflicts_posted_) return;
  conflicts_posted_ = true;
  asio::post(io_, [w = weak_from_this()] {
    if (auto self = w.lock()) {
      self->conflicts_posted_ = false;
      self->report_conflicts();
    }
  });
}

// ---- queries ----

TakeInfo MqttLink::Impl::take_info(std::size_t slot) const {
  if (slot >= takes_.size()) return {};
  const Take& t = takes_[slot];
  return {join(directory_.publishers(slot)), t.fresh, t.value, t.text};
}

std::vector<std::string> MqttLink::Impl::also_given_by(std::size_t slot) const { return directory_.other_givers(slot); }

}  // namespace pb::mqtt
