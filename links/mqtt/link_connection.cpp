// MqttLink's connection: one attempt after another (resolve, connect, TLS, CONNECT), libmosquitto's
// socket in the loop, keepalive, and what a failure or a loss says and does.
#include <fcntl.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <boost/asio/post.hpp>
#include <cerrno>
#include <cstring>

#include "links/mqtt/link_impl.hpp"
#include "links/mqtt/payload.hpp"

namespace pb::mqtt {

using boost::system::error_code;

namespace {
// Reads handled per wake-up before the loop serves others (a burst of thousands of values).
constexpr int kReadsPerWake = 64;
}  // namespace

// ---- one attempt ----

void MqttLink::Impl::begin_attempt() {
  facts_ = {};
  error_code not_an_address;
  asio::ip::make_address(cfg_.broker.host, not_an_address);
  endpoints_ = {cfg_.broker.host};
  endpoint_ = 0;
  if (!not_an_address) {
    connect_to(cfg_.broker.host);
    return;
  }
  // libmosquitto would look the name up itself, blocking the loop for as long as DNS takes.
  phase_ = Phase::resolving;
  resolver_.async_resolve(
      cfg_.broker.host, std::to_string(cfg_.broker.port),
      [w = weak_from_this()](const error_code& ec, const asio::ip::tcp::resolver::results_type& results) {
        auto self = w.lock();
        if (!self || !self->running_ || self->phase_ != Phase::resolving || ec == asio::error::operation_aborted)
          return;
        if (ec || results.empty()) {
          FailureFacts f;
          f.dns_error = ec ? ec.message() : "no address";
          self->attempt_failed(f);
          return;
        }
        // TLS checks the certificate against the name, so libmosquitto is given the name (it
        // looks it up again, answered from where the first look-up was); plain MQTT each address
        // in turn (localhost may be ::1 first, where nothing listens).
        if (!self->cfg_.broker.tls) {
          self->endpoints_.clear();
          for (const auto& r : results) {
            const std::string a = r.endpoint().address().to_string();
            if (std::find(self->endpoints_.begin(), self->endpoints_.end(), a) == self->endpoints_.end())
              self->endpoints_.push_back(a);
          }
        }
        self->connect_to(self->endpoints_.front());
      });
}

MosquittoPtr MqttLink::Impl::make_client(std::string* why) {
  MosquittoPtr m(mosquitto_new(client_id_.c_str(), true, this));
  if (!m) {
    *why = std::string("cannot create an MQTT client: ") + std::strerror(errno);
    return nullptr;
  }
  auto check = [&](int rc, const char* what) {
    if (rc == MOSQ_ERR_SUCCESS) return true;
    *why = std::string(what) + ": " + mosquitto_strerror(rc);
    return false;
  };
  const std::string offline(kOffline);
  if (!check(mosquitto_int_option(m.get(), MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311), "MQTT 3.1.1") ||
      // A lamp test pressed on one panel lights the others now, not after Nagle's 40 ms.
      !check(mosquitto_int_option(m.get(), MOSQ_OPT_TCP_NODELAY, 1), "TCP_NODELAY"))
    return nullptr;
  // An observer is no panel: nothing of it may outlive it on the broker.
  if (!cfg_.observe_only &&
      !check(
          mosquitto_will_set(m.get(), status_topic_.c_str(), static_cast<int>(offline.size()), offline.data(), 1, true),
          "the Last Will"))
    return nullptr;
  if (!cfg_.username.empty() &&
      !check(mosquitto_username_pw_set(m.get(), cfg_.username.c_str(), password_ ? password_->c_str() : nullptr),
             "username"))
    return nullptr;
  if (cfg_.broker.tls) {
    const int rc = cfg_.ca_file.empty()
                       ? mosquitto_int_option(m.get(), MOSQ_OPT_TLS_USE_OS_CERTS, 1)
                       : mosquitto_tls_set(m.get(), cfg_.ca_file.c_str(), nullptr, nullptr, nullptr, nullptr);
    if (!check(rc,
               ("TLS with ca_file " + (cfg_.ca_file.empty() ? std::string("(the system's)") : cfg_.ca_file)).c_str()))
      return nullptr;
  }
  mosquitto_connect_callback_set(m.get(), cb_connect);
  mosquitto_disconnect_callback_set(m.get(), cb_disconnect);
  mosquitto_subscribe_callback_set(m.get(), cb_subscribe);
  mosquitto_message_callback_set(m.get(), cb_message);
  mosquitto_log_callback_set(m.get(), cb_log);
  return m;
}

void MqttLink::Impl::connect_to(const std::string& target) {
  std::string why;
  client_ = make_client(&why);
  if (!client_) {
    FailureFacts f;
    f.log_error = why;
    f.mosq_rc = MOSQ_ERR_UNKNOWN;
    attempt_failed(f);
    return;
  }
  phase_ = Phase::connecting;
  int rc;
  {
    InCall g(*this);
    errno = 0;
    // Non-blocking: returns with the TCP connect (and TLS handshake) under way, CONNECT queued.
    rc = mosquitto_connect_async(client_.get(), target.c_str(), cfg_.broker.port, cfg_.keepalive);
  }
  const int err = errno;
  const int fd = rc == MOSQ_ERR_SUCCESS ? mosquitto_socket(client_.get()) : -1;
  const int mine = fd >= 0 ? ::fcntl(fd, F_DUPFD_CLOEXEC, 0) : -1;
  error_code ec;
  if (mine >= 0) {
    sock_.emplace(io_);
    sock_->assign(mine, ec);  // the loop's registration; fails only when the system is out of resources
    if (ec) ::close(mine);
  }
  if (mine < 0 || ec) {
    FailureFacts f = facts_;
    f.mosq_rc = rc == MOSQ_ERR_SUCCESS ? MOSQ_ERR_ERRNO : rc;
    f.sys_errno = rc == MOSQ_ERR_SUCCESS ? (ec ? ec.value() : errno) : err;
    sock_.reset();
    drop_client();
    attempt_failed(f);
    return;
  }
  write_pending();
  after_io();
}

// ---- the socket in the loop ----
//
// Asio's reactor is edge-triggered (epoll EPOLLET), so a wait is armed only once libmosquitto
// has met EAGAIN on that side: reads are drained until the socket holds nothing (FIONREAD; a TLS
// record's rest is read by libmosquitto itself), writes are tried before waiting for room.

void MqttLink::Impl::arm_read() {
  if (reading_ || !sock_) return;
  reading_ = true;
  sock_->async_wait(asio::posix::descriptor_base::wait_read, [w = weak_from_this(), gen = gen_](const error_code& ec) {
    auto self = w.lock();
    if (!self || gen != self->gen_) return;
    self->reading_ = false;
    if (!ec && self->running_) self->on_io(true);
  });
}

void MqttLink::Impl::arm_write() {
  if (writing_ || !sock_) return;
  writing_ = true;
  sock_->async_wait(asio::posix::descriptor_base::wait_write, [w = weak_from_this(), gen = gen_](const error_code& ec) {
    auto self = w.lock();
    if (!self || gen != self->gen_) return;
    self->writing_ = false;
    if (!ec && self->running_) self->on_io(false);
  });
}

void MqttLink::Impl::on_io(bool readable) {
  if (!client_ || !sock_) return;
  if (phase_ == Phase::connecting) {
    // A refused or unreachable connect shows here first (libmosquitto would only see it as a
    // failed write, or, during a TLS handshake, not at all).
    int err = 0;
    socklen_t len = sizeof err;
    if (::getsockopt(sock_->native_handle(), SOL_SOCKET, SO_ERROR, &err, &len) == 0 && err != 0) {
      note_failure(MOSQ_ERR_ERRNO, err);
      lost_ = true;
      after_io();
      return;
    }
  }
  // While connecting, a writable socket may be the TLS handshake's turn, which loop_read drives.
  const bool more = (readable || phase_ == Phase::connecting) && read_drain();
  if (client_ && !lost_) write_pending();
  after_io(more);
}

bool MqttLink::Impl::read_drain() {
  mosquitto* m = client_.get();
  for (int i = 0; i < kReadsPerWake; ++i) {
    int rc;
    {
      InCall g(*this);
      errno = 0;
      rc = mosquitto_loop_read(m, 1);
    }
    const int err = errno;
    if (!running_ || m != client_.get()) return false;  // stopped from inside a callback
    if (rc != MOSQ_ERR_SUCCESS || mosquitto_socket(m) < 0) {
      note_failure(rc, err);
      lost_ = true;
      return false;
    }
    int queued = 0;
    if (::ioctl(sock_->native_handle(), FIONREAD, &queued) != 0 || queued <= 0) return false;
  }
  return true;  // more is waiting: read on in a later turn
}

void MqttLink::Impl::write_pending() {
  mosquitto* m = client_.get();
  if (!m || !mosquitto_want_write(m)) return;
  int rc;
  {
    InCall g(*this);
    errno = 0;
    rc = mosquitto_loop_write(m, 1);
  }
  const int err = errno;
  if (!running_ || m != client_.get()) return;
  if (rc != MOSQ_ERR_SUCCESS || mosquitto_socket(m) < 0) {
    note_failure(rc, err);
    lost_ = true;
  }
}

void MqttLink::Impl::after_io(bool more_to_read) {
  if (dying_) finish_teardown();
  if (!running_) return;
  if (lost_) {
    handle_loss();
    return;
  }
  if (!client_ || !sock_) return;
  if (mosquitto_want_write(client_.get())) arm_write();
  if (!more_to_read) {
    arm_read();
    return;
  }
  asio::post(io_, [w = weak_from_this(), gen = gen_] {
    if (auto self = w.lock(); self && gen == self->gen_ && self->running_) self->on_io(true);
  });
}

void MqttLink::Impl::pump() {
  if (in_mosq_ > 0 || !client_) return;  // inside a call: written once it has returned
  write_pending();
  if (lost_) {
    // Handled from the loop: the daemon's call must not reach the listener.
    asio::post(io_, [w = weak_from_this(), gen = gen_] {
      if (auto self = w.lock(); self && gen == self->gen_) self->after_io();
    });
    return;
  }
  if (mosquitto_want_write(client_.get())) arm_write();
}

// ---- failures, loss and retry ----

void MqttLink::Impl::note_failure(int rc, int err) {
  if (facts_.mosq_rc == 0 || facts_.mosq_rc == MOSQ_ERR_SUCCESS) facts_.mosq_rc = rc;
  if (facts_.sys_errno == 0 && (rc == MOSQ_ERR_ERRNO || rc == MOSQ_ERR_CONN_LOST || rc == MOSQ_ERR_SUCCESS))
    facts_.sys_errno = err;
}

void MqttLink::Impl::handle_loss() {
  FailureFacts f = facts_;
  f.session = session();
  lost_ = false;
  facts_ = {};
  drop_client();
  phase_ = Phase::waiting;
  if (!f.session) {
    attempt_failed(f);
    return;
  }
  const Failure why = describe_failure(cfg_.broker, f);
  last_reason_ = why.short_reason;
  failing_ = true;
  failing_kind_ = Failure::Kind::lost;
  all_takes_stale();
  if (!running_) return;
  listener_.on_link_state(false, why.sentence + "; reconnecting");
  if (!running_ || phase_ != Phase::waiting) return;
  schedule_retry();
}

void MqttLink::Impl::attempt_failed(const FailureFacts& facts) {
  if (client_) drop_client();
  // The name has another address: try it now (the broker may listen on only one of them).
  if (facts.connack < 0 && facts.dns_error.empty() && endpoint_ + 1 < endpoints_.size()) {
    connect_to(endpoints_[++endpoint_]);
    return;
  }
  phase_ = Phase::waiting;
  ++c_.connect_failures;
  report_failure(describe_failure(cfg_.broker, facts));
  if (!running_ || phase_ != Phase::waiting) return;
  schedule_retry();
}

void MqttLink::Impl::report_failure(const Failure& f) {
  last_reason_ = f.short_reason;
  // Once per streak: a broker that is down fails every attempt, and the log says it once with
  // what to check (again only if the reason changes), then once when it connects.
  if (failing_ && f.kind == failing_kind_) return;
  failing_ = true;
  failing_kind_ = f.kind;
  listener_.on_link_state(false, f.sentence + "; retrying");
}

void MqttLink::Impl::schedule_retry() {
  const auto delay = backoff_.next();
  retry_at_ = Clock::now() + delay;
  retry_timer_.expires_after(delay);
  retry_timer_.async_wait([w = weak_from_this()](const error_code& ec) {
    auto self = w.lock();
    if (!self || ec || !self->running_ || self->phase_ != Phase::waiting) return;
    self->begin_attempt();
  });
}

// ---- keepalive and the slow checks ----

void MqttLink::Impl::arm_misc_timer() {
  misc_timer_.expires_after(std::chrono::seconds(1));
  misc_timer_.async_wait([w = weak_from_this()](const error_code& ec) {
    auto self = w.lock();
    if (!self || ec || !self->running_) return;
    self->on_misc_timer();
  });
}

void MqttLink::Impl::on_misc_timer() {
  arm_misc_timer();
  if (!client_ || !sock_) return;
  {
    // PINGREQ when due; closes the connection when the broker has not answered within the
    // keepalive (also a CONNACK that never comes).
    mosquitto* m = client_.get();
    int rc;
    {
      InCall g(*this);
      errno = 0;
      rc = mosquitto_loop_misc(m);
    }
    const int err = errno;
    if (!running_ || m != client_.get()) return;
    if ((rc != MOSQ_ERR_SUCCESS && rc != MOSQ_ERR_NO_CONN) || mosquitto_socket(m) < 0) {
      note_failure(rc == MOSQ_ERR_SUCCESS ? MOSQ_ERR_KEEPALIVE : rc, err);
      lost_ = true;
    }
  }
  // "online" did not come back (a broker whose ACL hides $panel topics from us): go on without
  // knowing the others' status; their values then count as anonymous ones.
  if (!lost_ && phase_ == Phase::announcing && Clock::now() - session_started_ > std::chrono::seconds(3)) {
    echo_missing_ = true;
    announced_now();
  }
  if (!lost_) write_pending();
  after_io();
}

}  // namespace pb::mqtt
