// MqttLink: lifecycle (start, stop, teardown), the state line, libmosquitto's callbacks and the facade.
#include <unistd.h>

#include <boost/asio/post.hpp>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "links/mqtt/link_impl.hpp"
#include "links/mqtt/payload.hpp"
#include "links/mqtt/topics.hpp"

namespace pb::mqtt {

using boost::system::error_code;

namespace {

void init_library() {
  static const bool done = [] {
    mosquitto_lib_init();
    // libmosquitto writes with write(2) (lib/net_mosq.c), and writing to a connection the broker
    // has reset raises SIGPIPE, whose default action ends the process. Left alone if the program
    // handles it itself.
    struct sigaction sa {};
    if (::sigaction(SIGPIPE, nullptr, &sa) == 0 && sa.sa_handler == SIG_DFL) std::signal(SIGPIPE, SIG_IGN);
    return true;
  }();
  (void)done;
}

std::string seconds_text(Clock::duration d) {
  const double s = std::chrono::duration<double>(d).count();
  char buf[32];
  if (s < 1)
    std::snprintf(buf, sizeof buf, "%.1f s", s < 0 ? 0.0 : s);
  else
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  return buf;
}

}  // namespace

// ---- construction and lifecycle ----

MqttLink::Impl::Impl(asio::io_context& io, ShareConfig cfg, std::string panel, ShareListener& listener)
    : io_(io),
      cfg_(std::move(cfg)),
      panel_(std::move(panel)),
      listener_(listener),
      client_id_(cfg_.client_id.empty() ? "panelbridge-" + panel_ : cfg_.client_id),
      status_topic_(panel_topic(cfg_.prefix, panel_, PanelTopic::status)),
      gives_topic_(panel_topic(cfg_.prefix, panel_, PanelTopic::gives)),
      pacer_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cfg_.min_period))),
      resolver_(io),
      retry_timer_(io),
      misc_timer_(io),
      hold_timer_(io),
      confirm_timer_(io),
      expiry_timer_(io) {
  init_library();
  directory_.set_own(panel_, {}, {});
}

MqttLink::Impl::~Impl() {
  // Not from inside a libmosquitto call: a handler running one holds this object alive.
  stop();
  if (dying_) finish_teardown();
}

std::optional<std::string> MqttLink::Impl::start() {
  if (running_) return std::nullopt;
  if (auto bad = check_panel_name(panel_)) return "share link: " + *bad;
  if (auto bad = check_prefix(cfg_.prefix)) return "share link: share.mqtt.prefix " + *bad;
  password_.reset();
  if (!cfg_.password_file.empty()) {
    if (auto bad = check_password_file_mode(cfg_.password_file)) return "share link: " + *bad;
    std::ifstream in(cfg_.password_file, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    if (!in) return "share link: cannot read password_file " + cfg_.password_file + ": " + std::strerror(errno);
    std::string pw = ss.str();
    while (!pw.empty() && (pw.back() == '\n' || pw.back() == '\r')) pw.pop_back();
    if (pw.empty()) return "share link: password_file " + cfg_.password_file + " is empty; write the password in it";
    password_ = std::move(pw);
  }
  if (cfg_.broker.tls && !cfg_.ca_file.empty() && ::access(cfg_.ca_file.c_str(), R_OK) != 0)
    return "share link: cannot read ca_file " + cfg_.ca_file + ": " + std::strerror(errno) +
           " (the CA certificate, PEM, that signed the broker's)";
  if (!cfg_.username.empty() && cfg_.username.find('\0') != std::string::npos)
    return "share link: share.mqtt.username holds a NUL character";
  running_ = true;
  phase_ = Phase::waiting;
  failing_ = false;
  last_reason_.clear();
  backoff_.reset();
  arm_misc_timer();
  // Not from here: a failure at once would call the listener from inside the daemon's call.
  asio::post(io_, [w = weak_from_this()] {
    if (auto self = w.lock(); self && self->running_ && self->phase_ == Phase::waiting) self->begin_attempt();
  });
  return std::nullopt;
}

void MqttLink::Impl::stop() {
  if (!running_) return;
  running_ = false;
  const bool had_session = session();
  phase_ = Phase::stopped;
  for (auto* t : {&retry_timer_, &misc_timer_, &hold_timer_, &confirm_timer_, &expiry_timer_}) t->cancel();
  hold_armed_ = expiry_armed_ = false;
  resolver_.cancel();
  for (auto& t : takes_) t.fresh = false;  // silently: the listener is not called again
  if (client_ && had_session) {
    // Others see the values we gave go stale now, rather than after a keepalive.
    publish_status(false);
    InCall g(*this);
    mosquitto_disconnect(client_.get());  // outside a callback this writes "offline" and DISCONNECT now
  }
  if (in_mosq_ > 0) {
    // Inside one of libmosquitto's calls (the listener stopped us from a callback): the client is
    // torn down once that call has returned. (Only one can be in a call: a client made after
    // this stop() is made by a later handler.)
    if (client_) dying_ = std::move(client_);
    dying_flush_ = had_session;
    dying_sock_ = std::move(sock_);
    sock_.reset();
    ++gen_;
    reading_ = writing_ = false;
  } else {
    drop_client();
  }
  lost_ = false;
  facts_ = {};
}

void MqttLink::Impl::finish_teardown() {
  if (in_mosq_ > 0 || !dying_) return;
  if (dying_flush_ && mosquitto_want_write(dying_.get())) {
    InCall g(*this);
    mosquitto_loop_write(dying_.get(), 1);  // "offline" and DISCONNECT, queued inside the callback
  }
  if (dying_sock_) {
    error_code ignored;
    dying_sock_->close(ignored);
    dying_sock_.reset();
  }
  dying_.reset();
}

void MqttLink::Impl::drop_client() {
  ++gen_;
  reading_ = writing_ = false;
  if (sock_) {
    error_code ignored;
    sock_->close(ignored);
    sock_.reset();
  }
  client_.reset();
  panels_mid_ = -1;
  takes_mids_.clear();
  awaiting_echo_ = false;
  for (auto& g : gives_) g.current = false;
}

std::string MqttLink::Impl::state_text() const {
  const std::string b = broker_text();
  switch (phase_) {
    case Phase::stopped:
      return "stopped";
    case Phase::waiting: {
      std::string s = "connecting to " + b;
      if (!last_reason_.empty())
        s += " (retry in " + seconds_text(retry_at_ - Clock::now()) + ": " + last_reason_ + ")";
      return s;
    }
    case Phase::resolving:
      return "connecting to " + b + " (resolving " + cfg_.broker.host + ")";
    case Phase::connecting:
      return "connecting to " + b + (last_reason_.empty() ? std::string() : " (last try: " + last_reason_ + ")");
    case Phase::announcing:
    case Phase::subscribing:
      return "connected to " + b + ", subscribing";
    case Phase::connected:
      return "connected to " + b +
             (echo_missing_ ? " (this panel's own status never came back: check that the broker's ACL lets " +
                                  client_id_ + " publish and subscribe " + cfg_.prefix + "/$panel/#)"
                            : std::string());
  }
  return "?";
}

// ---- libmosquitto's callbacks ----
// They act only for the client that is live now (a dying one is finishing the call stop()
// interrupted). errno is kept for the caller's checks after the call.

void MqttLink::Impl::cb_connect(mosquitto* m, void* obj, int rc) {
  const int saved = errno;
  if (auto* self = static_cast<Impl*>(obj); self->accepts(m)) self->on_connack(rc);
  errno = saved;
}

void MqttLink::Impl::cb_disconnect(mosquitto* m, void* obj, int rc) {
  const int err = errno;
  if (auto* self = static_cast<Impl*>(obj); self->accepts(m)) self->on_disconnect(rc, err);
  errno = err;
}

void MqttLink::Impl::cb_subscribe(mosquitto* m, void* obj, int mid, int, const int*) {
  const int saved = errno;
  if (auto* self = static_cast<Impl*>(obj); self->accepts(m)) self->on_subscribed(mid);
  errno = saved;
}

void MqttLink::Impl::cb_message(mosquitto* m, void* obj, const mosquitto_message* msg) {
  const int saved = errno;
  if (auto* self = static_cast<Impl*>(obj); msg && self->accepts(m)) self->on_message(*msg);
  errno = saved;
}

void MqttLink::Impl::cb_log(mosquitto* m, void* obj, int level, const char* text) {
  const int saved = errno;
  if (auto* self = static_cast<Impl*>(obj); self->accepts(m)) self->on_log(level, text);
  errno = saved;
}

// ---- libmosquitto's events ----

void MqttLink::Impl::on_connack(int rc) {
  if (rc != 0) {
    facts_.connack = rc;  // the broker closes the connection next; handled after the call
    return;
  }
  phase_ = Phase::announcing;
  // The log callback is for why a connection fails (its OpenSSL and socket errors, before a
  // session). With it set, libmosquitto formats a debug line (vsnprintf and malloc) for every
  // PUBLISH sent and received: under bench_share a third of the link's instructions. The
  // client is made anew for every connection, with the callback set again.
  mosquitto_log_callback_set(client_.get(), nullptr);
  session_started_ = Clock::now();
  echo_missing_ = false;
  backoff_.reset();
  ++c_.connects;
  if (ever_connected_) ++c_.reconnects;
  ever_connected_ = true;
  announce();
  subscribe_panels();
}

void MqttLink::Impl::on_disconnect(int rc, int err) {
  if (rc == MOSQ_ERR_SUCCESS) return;  // our own DISCONNECT
  note_failure(rc, err);
  lost_ = true;
}

void MqttLink::Impl::on_log(int level, const char* text) {
  if (level == MOSQ_LOG_ERR && text) facts_.log_error = text;
}

// ---- the facade ----

std::vector<SharedDataref> number_datarefs(const std::vector<std::string>& names) {
  std::vector<SharedDataref> out;
  out.reserve(names.size());
  for (const auto& n : names) out.emplace_back(n);
  return out;
}

MqttLink::MqttLink(asio::io_context& loop, ShareConfig config, std::string panel, ShareListener& listener)
    : impl_(std::make_shared<Impl>(loop, std::move(config), std::move(panel), listener)) {}

MqttLink::~MqttLink() { impl_->stop(); }

std::vector<std::string> MqttLink::set_datarefs(std::vector<SharedDataref> gives, std::vector<SharedDataref> takes) {
  return impl_->set_datarefs(std::move(gives), std::move(takes));
}
bool MqttLink::publish(std::size_t give_slot, double value) { return impl_->publish(give_slot, value); }
bool MqttLink::publish_text(std::size_t give_slot, std::string_view text) {
  return impl_->publish_text(give_slot, text);
}
void MqttLink::withdraw(std::size_t give_slot) { impl_->withdraw(give_slot); }
std::optional<std::string> MqttLink::start() { return impl_->start(); }
void MqttLink::stop() { impl_->stop(); }
bool MqttLink::connected() const { return impl_->connected(); }
std::string MqttLink::state_text() const { return impl_->state_text(); }
ShareCounters MqttLink::counters() const { return impl_->counters(); }
TakeInfo MqttLink::take_info(std::size_t take_slot) const { return impl_->take_info(take_slot); }
std::vector<std::string> MqttLink::also_given_by(std::size_t give_slot) const {
  return impl_->also_given_by(give_slot);
}
const std::string& MqttLink::client_id() const { return impl_->client_id(); }

}  // namespace pb::mqtt
