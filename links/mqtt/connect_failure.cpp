#include "links/mqtt/connect_failure.hpp"

#include <mosquitto.h>

#include <cerrno>
#include <cstring>

namespace pb::mqtt {
namespace {

// "Connection Refused: bad user name or password." -> "bad user name or password"
std::string connack_reason(int code) {
  std::string s = mosquitto_connack_string(code);
  if (const auto colon = s.find(": "); colon != std::string::npos) s = s.substr(colon + 2);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

// "OpenSSL Error[0]: error:0A000086:SSL routines::certificate verify failed" -> "certificate verify failed"
std::string tls_reason(const std::string& log) {
  if (log.empty()) return "TLS handshake failed";
  const auto colon = log.rfind(':');
  std::string s = colon == std::string::npos ? log : log.substr(colon + 1);
  while (!s.empty() && s.front() == ' ') s.erase(0, 1);
  return s.empty() ? log : s;
}

}  // namespace

Failure describe_failure(const BrokerAddress& b, const FailureFacts& f) {
  using Kind = Failure::Kind;
  const std::string at = "the MQTT broker at " + b.text();
  const std::string port = std::to_string(b.port);
  Failure out;
  auto set = [&](Kind k, std::string shrt, std::string sentence) {
    out.kind = k;
    out.short_reason = std::move(shrt);
    out.sentence = std::move(sentence);
    return out;
  };
  if (!f.dns_error.empty())
    return set(Kind::dns, f.dns_error,
               "cannot resolve the MQTT broker's host '" + b.host + "': " + f.dns_error +
                   "; check share.mqtt.broker (a name DNS or /etc/hosts knows, or the broker's address)");
  if (f.connack > 0) {
    const std::string why = connack_reason(f.connack);
    if (f.connack == 4 || f.connack == 5)
      return set(Kind::auth, why,
                 at + " refused the connection: " + why +
                     "; check share.mqtt.username and password_file against the broker's password file "
                     "(mosquitto_passwd) and its ACL");
    return set(Kind::rejected, why,
               at + " refused the connection: " + why +
                   (f.connack == 1   ? "; it must speak MQTT 3.1.1"
                    : f.connack == 2 ? "; check share.mqtt.client_id"
                                     : "; see the broker's log"));
  }
  const bool tls =
      f.mosq_rc == MOSQ_ERR_TLS || (b.tls && !f.session && f.log_error.find("OpenSSL") != std::string::npos);
  if (tls) {
    const std::string why = tls_reason(f.log_error);
    return set(Kind::tls, why,
               "TLS with " + at + " failed: " + why +
                   "; check share.mqtt.ca_file (the CA that signed the broker's certificate) and that the "
                   "certificate names '" +
                   b.host + "'");
  }
  if (f.mosq_rc == MOSQ_ERR_KEEPALIVE && !f.session)
    return set(
        Kind::timeout, "no answer",
        "no answer from " + at + "; check that it is an MQTT broker's port and that no firewall drops port " + port);
  if (f.sys_errno == ECONNREFUSED)
    return set(Kind::refused, std::strerror(ECONNREFUSED),
               "cannot connect to " + at + ": " + std::strerror(ECONNREFUSED) +
                   "; check that the broker runs there (systemctl status mosquitto) and listens on port " + port +
                   " (listener " + port + " in mosquitto.conf)");
  if (f.sys_errno == ENETUNREACH || f.sys_errno == EHOSTUNREACH || f.sys_errno == ETIMEDOUT ||
      f.sys_errno == EADDRNOTAVAIL)
    return set(Kind::unreachable, std::strerror(f.sys_errno),
               "cannot connect to " + at + ": " + std::strerror(f.sys_errno) +
                   "; check share.mqtt.broker and this machine's network route to it");
  if (f.session) {
    std::string why = f.mosq_rc == MOSQ_ERR_KEEPALIVE ? std::string("no answer to keepalive pings")
                      : f.sys_errno != 0              ? std::string(std::strerror(f.sys_errno))
                      : f.mosq_rc == MOSQ_ERR_CONN_LOST || f.mosq_rc == 0
                          ? std::string("the broker closed the connection")
                          : std::string(mosquitto_strerror(f.mosq_rc));
    return set(Kind::lost, why, "lost " + at + ": " + why);
  }
  if (f.mosq_rc == MOSQ_ERR_CONN_LOST || (f.mosq_rc == MOSQ_ERR_ERRNO && f.sys_errno == ECONNRESET) ||
      f.sys_errno == EPIPE)
    return set(
        Kind::closed, "closed before accepting",
        at + " closed the connection before accepting it; " +
            (b.tls ? "if that port does not speak TLS write mqtt://" : "if that port speaks TLS write mqtts://") +
            (b.host.find(':') != std::string::npos ? "[" + b.host + "]" : b.host) + ":" + port +
            ", and see the broker's log");
  const std::string why = f.sys_errno != 0 ? std::string(std::strerror(f.sys_errno))
                          : f.mosq_rc != 0 ? std::string(mosquitto_strerror(f.mosq_rc))
                                           : std::string("the connection failed");
  return set(Kind::other, why, "cannot connect to " + at + ": " + why);
}

}  // namespace pb::mqtt
