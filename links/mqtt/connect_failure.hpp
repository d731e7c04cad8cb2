#pragma once
// Why a connection to the broker failed or ended, as a sentence for the log that says what to
// check, and as a few words for the state line ("retry in 2 s: Connection refused"). The link
// collects the facts while libmosquitto works (its return code, errno, the CONNACK's code, its
// last error log line) and asks here once the call has returned.
#include <string>

#include "links/mqtt/share_config.hpp"

namespace pb::mqtt {

struct FailureFacts {
  int mosq_rc = 0;        // MOSQ_ERR_*: what the failing libmosquitto call returned (0: none)
  int sys_errno = 0;      // errno at the failure, or the socket's SO_ERROR (0: none)
  int connack = -1;       // the broker's CONNACK code when it refused (-1: no refusal)
  std::string log_error;  // libmosquitto's last MOSQ_LOG_ERR line (TLS errors land there)
  std::string dns_error;  // the resolver's message when the name was not found
  bool session = false;   // the broker had accepted the connection (a loss, not a failed attempt)
};

struct Failure {
  enum class Kind { refused, unreachable, dns, auth, rejected, tls, timeout, closed, lost, other };
  Kind kind = Kind::other;
  std::string sentence;      // "cannot connect to the MQTT broker at H:P: Connection refused; check ..."
  std::string short_reason;  // "Connection refused"
};

Failure describe_failure(const BrokerAddress& broker, const FailureFacts& facts);

}  // namespace pb::mqtt
