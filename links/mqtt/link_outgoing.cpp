// MqttLink's gives: what this panel publishes, coalesced per dataref, confirmed for stale_after,
// announced on every connection.
#include <boost/asio/post.hpp>
#include <cmath>

#include "links/mqtt/gives_payload.hpp"
#include "links/mqtt/link_impl.hpp"
#include "links/mqtt/payload.hpp"
#include "links/mqtt/share_pattern.hpp"
#include "links/mqtt/topics.hpp"

namespace pb::mqtt {

using boost::system::error_code;

bool MqttLink::Impl::mosq_publish(const std::string& topic, std::string_view payload, int qos, bool retain) {
  if (!client_) return false;
  // Outside a callback this writes at once (what does not fit waits in libmosquitto for
  // loop_write); inside one it is queued and written when the call returns.
  const int rc = mosquitto_publish(client_.get(), nullptr, topic.c_str(), static_cast<int>(payload.size()),
                                   payload.data(), qos, retain);
  return rc == MOSQ_ERR_SUCCESS;
}

void MqttLink::Impl::publish_status(bool online) {
  // An observer's "online" only tells the link its retained messages are in (never retained,
  // and no "offline": it was never a panel).
  if (cfg_.observe_only) {
    if (online) mosq_publish(status_topic_, kOnline, 1, false);
    return;
  }
  mosq_publish(status_topic_, online ? kOnline : kOffline, 1, true);
}

void MqttLink::Impl::publish_gives_list() {
  if (cfg_.observe_only) return;
  std::vector<std::string> names;
  for (const auto& g : gives_)
    if (g.valid) names.push_back(g.name);
  mosq_publish(gives_topic_, gives_payload(names), 1, true);
}

// Every connection announces in an order that keeps a subscriber from taking an old value for a
// current one: a retained value of ours must always have our "online" before it.
//   at CONNACK: who gives what, and an empty payload on every given topic, which deletes what an
//     earlier run (killed before it could withdraw) left retained;
//   once our "online" has come back (after every panel's status and gives were subscribed): every
//     fresh given value. A subscriber replaying a retained value then finds us online.
void MqttLink::Impl::announce() {
  if (cfg_.observe_only) return;  // gives nothing
  publish_gives_list();
  const auto now = Clock::now();
  for (std::size_t i = 0; i < gives_.size(); ++i) {
    if (!gives_[i].valid) continue;
    if (mosq_publish(gives_[i].topic, {}, 0, true)) {
      ++c_.published;
      ++c_.withdrawals;
    }
    pacer_.note_sent(i, now);
  }
}

void MqttLink::Impl::send_values() {
  const auto now = Clock::now();
  for (std::size_t i = 0; i < gives_.size(); ++i) {
    if (!gives_[i].valid) continue;
    if (gives_[i].fresh) send_give(i, false);
    pacer_.note_sent(i, now);
  }
  arm_confirm_timer();
}

void MqttLink::Impl::send_give(std::size_t slot, bool confirmation) {
  Give& g = gives_[slot];
  std::string number;
  std::string_view payload;
  if (g.fresh) {
    if (g.kind == ValueKind::text) {
      payload = g.text;
    } else {
      number = number_payload(g.value);
      payload = number;
    }
  }
  // Values are retained (a panel that starts later gets them at once) at QoS 0: a lost one is
  // superseded by the next, or by the confirmation.
  if (!mosq_publish(g.topic, payload, 0, true)) return;
  g.current = true;
  ++c_.published;
  if (payload.empty()) ++c_.withdrawals;
  if (confirmation) ++c_.confirmations;
}

void MqttLink::Impl::mark_give(std::size_t slot) {
  gives_[slot].current = false;
  if (!pacer_.mark(slot)) ++c_.coalesced;
  schedule_flush();
}

bool MqttLink::Impl::publish(std::size_t slot, double value) {
  if (slot >= gives_.size() || !gives_[slot].valid || !std::isfinite(value)) return false;
  Give& g = gives_[slot];
  if (g.fresh && g.kind == ValueKind::number && g.value == value && (g.current || pacer_.pending(slot))) return true;
  g.kind = ValueKind::number;
  g.value = value;
  g.fresh = true;
  mark_give(slot);
  return true;
}

bool MqttLink::Impl::publish_text(std::size_t slot, std::string_view text) {
  if (slot >= gives_.size() || !gives_[slot].valid) return false;
  if (text.empty() || check_text_payload(text) != Refusal::none) return false;
  Give& g = gives_[slot];
  if (g.fresh && g.kind == ValueKind::text && g.text == text && (g.current || pacer_.pending(slot))) return true;
  g.kind = ValueKind::text;
  g.text.assign(text);
  g.fresh = true;
  mark_give(slot);
  return true;
}

void MqttLink::Impl::withdraw(std::size_t slot) {
  if (slot >= gives_.size() || !gives_[slot].valid || !gives_[slot].fresh) return;
  gives_[slot].fresh = false;
  mark_give(slot);  // the empty payload, coalesced like a value (the latest state goes out last)
}

void MqttLink::Impl::schedule_flush() {
  if (flush_posted_) return;
  flush_posted_ = true;
  asio::post(io_, [w = weak_from_this()] {
    if (auto self = w.lock()) {
      self->flush_posted_ = false;
      self->flush();
    }
  });
}

void MqttLink::Impl::flush() {
  // Not connected (or not announced yet): the values wait and go out with send_values().
  if (!running_ || !announced() || !client_) return;
  for (std::size_t slot : pacer_.take_due(Clock::now())) send_give(slot, false);
  arm_hold_timer();
  if (in_mosq_ == 0) {
    write_pending();
    after_io();
  }
}

void MqttLink::Impl::arm_hold_timer() {
  const auto due = pacer_.next_due();
  if (!due) return;
  if (hold_armed_ && hold_timer_.expiry() <= *due) return;
  hold_armed_ = true;
  hold_timer_.expires_at(*due);
  hold_timer_.async_wait([w = weak_from_this()](const error_code& ec) {
    if (ec == asio::error::operation_aborted) return;  // re-armed earlier, or stopped
    auto self = w.lock();
    if (!self) return;
    self->hold_armed_ = false;
    self->flush();
  });
}

// With stale_after, every fresh given value goes out at least every stale_after/3, changed or
// not: one timer for all, every stale_after/6, re-sends what has not been sent for about that
// long (so the gap stays under stale_after/3; never sooner than min_period).
void MqttLink::Impl::arm_confirm_timer() {
  if (!cfg_.stale_after) return;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*cfg_.stale_after / 6));
  confirm_timer_.expires_after(period);
  confirm_timer_.async_wait([w = weak_from_this()](const error_code& ec) {
    auto self = w.lock();
    if (!self || ec || !self->running_) return;
    self->on_confirm_timer();
  });
}

void MqttLink::Impl::on_confirm_timer() {
  if (!announced() || !client_) return;  // the next connection arms it again
  const auto now = Clock::now();
  const auto period = std::chrono::duration<double>(*cfg_.stale_after / 6);
  const auto threshold = std::chrono::duration_cast<Clock::duration>(
      std::max(period * 0.9, std::chrono::duration<double>(cfg_.min_period)));
  for (std::size_t i = 0; i < gives_.size(); ++i) {
    const Give& g = gives_[i];
    if (!g.valid || !g.fresh || pacer_.pending(i)) continue;
    const auto last = pacer_.last_sent(i);
    if (last && now - *last < threshold) continue;
    send_give(i, true);
    pacer_.note_sent(i, now);
  }
  arm_confirm_timer();
  write_pending();
  after_io();
}

// ---- the lists ----

std::vector<std::string> MqttLink::Impl::set_datarefs(std::vector<SharedDataref> gives,
                                                      std::vector<SharedDataref> takes) {
  std::vector<std::string> rejected;
  ++datarefs_gen_;
  const bool live = running_ && session() && client_;

  std::unordered_map<std::string, std::size_t> old_gives, old_takes;
  for (std::size_t i = 0; i < gives_.size(); ++i)
    if (gives_[i].valid) old_gives.emplace(gives_[i].name, i);
  for (std::size_t i = 0; i < takes_.size(); ++i)
    if (takes_[i].listening) old_takes.emplace(takes_[i].name, i);

  std::vector<Give> new_gives(gives.size());
  std::set<std::string> given;
  for (std::size_t i = 0; i < gives.size(); ++i) {
    Give& g = new_gives[i];
    g.name = std::move(gives[i].name);
    g.kind = gives[i].kind;
    if (auto bad = check_share_name(g.name, false)) {
      rejected.push_back(g.name + ": " + *bad);
      continue;
    }
    if (!given.insert(g.name).second) {
      rejected.push_back(g.name + ": given twice (the first slot carries it)");
      continue;
    }
    g.valid = true;
    g.topic = dataref_topic(cfg_.prefix, g.name);
    if (auto it = old_gives.find(g.name); it != old_gives.end()) {
      const Give& o = gives_[it->second];
      g.fresh = o.fresh;
      g.value = o.value;
      g.text = o.text;
      old_gives.erase(it);
    }
  }

  std::vector<Take> new_takes(takes.size());
  std::vector<std::string> added, removed;
  std::set<std::string> taken;
  for (std::size_t i = 0; i < takes.size(); ++i) {
    Take& t = new_takes[i];
    t.name = std::move(takes[i].name);
    t.kind = takes[i].kind;
    if (auto bad = check_share_name(t.name, false)) {
      rejected.push_back(t.name + ": " + *bad);
      continue;
    }
    // No echo: what this panel gives it only publishes.
    if (given.count(t.name) || !taken.insert(t.name).second) continue;
    t.listening = true;
    t.topic = dataref_topic(cfg_.prefix, t.name);
    if (auto it = old_takes.find(t.name); it != old_takes.end()) {
      const Take& o = takes_[it->second];
      t.fresh = o.fresh && o.kind == t.kind;
      t.confirmed = o.confirmed;
      t.value = o.value;
      t.text = o.text;
      old_takes.erase(it);
    } else {
      added.push_back(t.topic);
    }
  }
  for (const auto& [name, slot] : old_takes) removed.push_back(takes_[slot].topic);

  // A give no longer given: its retained value would outlive it (our status stays online).
  if (live)
    for (const auto& [name, slot] : old_gives)
      if (gives_[slot].current) mosq_publish(gives_[slot].topic, {}, 0, true);

  gives_ = std::move(new_gives);
  takes_ = std::move(new_takes);
  take_by_topic_.clear();
  std::vector<std::string> give_names(gives_.size()), take_names(takes_.size());
  for (std::size_t i = 0; i < gives_.size(); ++i)
    if (gives_[i].valid) give_names[i] = gives_[i].name;
  for (std::size_t i = 0; i < takes_.size(); ++i)
    if (takes_[i].listening) {
      take_names[i] = takes_[i].name;
      take_by_topic_.emplace(takes_[i].topic, i);
    }
  directory_.set_own(panel_, give_names, take_names);
  pacer_.reset(gives_.size());

  if (live && !announced()) {
    announce();  // the new list; send_values() and subscribe_takes() take it from here
  } else if (live) {
    publish_gives_list();
    for (std::size_t i = 0; i < gives_.size(); ++i)
      if (gives_[i].valid) mark_give(i);  // each sent once as it is now (a reload is rare)
  }
  if (live && announced()) {  // before that, subscribe_takes() takes the whole list
    unsubscribe_topics(removed);
    subscribe_topics(added, phase_ == Phase::subscribing);
  }
  if (live) pump();
  arm_expiry();
  post_conflicts();
  return rejected;
}

}  // namespace pb::mqtt
