#include "links/mqtt/broker_probe.hpp"

#include <mosquitto.h>

#include <cerrno>
#include <fstream>
#include <memory>
#include <sstream>

#include "links/mqtt/connect_failure.hpp"

namespace pb::mqtt {

namespace {

struct Probe {
  bool answered = false;
  int connack = -1;
  std::string log_error;
};

void on_connect(mosquitto*, void* self, int rc) {
  auto& p = *static_cast<Probe*>(self);
  p.answered = true;
  p.connack = rc;
}

void on_log(mosquitto*, void* self, int level, const char* text) {
  if (level == MOSQ_LOG_ERR && text) static_cast<Probe*>(self)->log_error = text;
}

std::optional<std::string> read_password(const std::string& path, std::string* out) {
  if (auto bad = check_password_file_mode(path)) return bad;
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in) return "cannot read password_file " + path;
  *out = ss.str();
  while (!out->empty() && (out->back() == '\n' || out->back() == '\r')) out->pop_back();
  return std::nullopt;
}

}  // namespace

std::optional<std::string> probe_broker(const ShareConfig& cfg, const std::string& panel,
                                        std::chrono::milliseconds wait) {
  static const int init = mosquitto_lib_init();
  (void)init;
  Probe probe;
  const std::string id = (cfg.client_id.empty() ? "panelbridge-" + panel : cfg.client_id) + "-check";
  std::unique_ptr<mosquitto, void (*)(mosquitto*)> m(mosquitto_new(id.c_str(), true, &probe), mosquitto_destroy);
  if (!m) return "cannot create an MQTT client";
  mosquitto_int_option(m.get(), MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311);
  mosquitto_connect_callback_set(m.get(), on_connect);
  mosquitto_log_callback_set(m.get(), on_log);
  std::string password;
  if (!cfg.password_file.empty())
    if (auto bad = read_password(cfg.password_file, &password)) return bad;
  if (!cfg.username.empty())
    mosquitto_username_pw_set(m.get(), cfg.username.c_str(), cfg.password_file.empty() ? nullptr : password.c_str());
  if (cfg.broker.tls) {
    const int rc = cfg.ca_file.empty() ? mosquitto_int_option(m.get(), MOSQ_OPT_TLS_USE_OS_CERTS, 1)
                                       : mosquitto_tls_set(m.get(), cfg.ca_file.c_str(), nullptr, nullptr, nullptr, nullptr);
    if (rc != MOSQ_ERR_SUCCESS) return "TLS with ca_file " + cfg.ca_file + ": " + mosquitto_strerror(rc);
  }
  FailureFacts facts;
  errno = 0;
  // Not blocking: a broker behind a dead route is given `wait`, not the OS's connect timeout.
  const int rc = mosquitto_connect_async(m.get(), cfg.broker.host.c_str(), cfg.broker.port, 10);
  if (rc != MOSQ_ERR_SUCCESS) {
    facts.mosq_rc = rc;
    facts.sys_errno = errno;
    facts.log_error = probe.log_error;
    if (rc == MOSQ_ERR_EAI) facts.dns_error = "the name was not found";
    return describe_failure(cfg.broker, facts).sentence;
  }
  const auto until = std::chrono::steady_clock::now() + wait;
  while (!probe.answered && std::chrono::steady_clock::now() < until) {
    const int lrc = mosquitto_loop(m.get(), 100, 1);
    if (lrc != MOSQ_ERR_SUCCESS && lrc != MOSQ_ERR_NO_CONN) {
      facts.mosq_rc = lrc;
      facts.sys_errno = errno;
      facts.log_error = probe.log_error;
      return describe_failure(cfg.broker, facts).sentence;
    }
  }
  if (!probe.answered) {
    facts.mosq_rc = MOSQ_ERR_TIMEOUT;
    return describe_failure(cfg.broker, facts).sentence;
  }
  if (probe.connack != 0) {
    facts.connack = probe.connack;
    return describe_failure(cfg.broker, facts).sentence;
  }
  mosquitto_disconnect(m.get());
  mosquitto_loop(m.get(), 100, 1);
  return std::nullopt;
}

}  // namespace pb::mqtt
