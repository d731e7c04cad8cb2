// The sentences the log gets when the broker cannot be reached: what failed, and what to check.
#include <gtest/gtest.h>
#include <mosquitto.h>

#include <cerrno>
#include <string>
#include <vector>

#include "links/mqtt/connect_failure.hpp"

namespace pb::mqtt {
namespace {

using Kind = Failure::Kind;
const BrokerAddress kBroker{"127.0.0.1", 1883, false};

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A failure of `kind`, said in short as `reason`, whose sentence names each of `parts`.
void expect_failure(const Failure& d, Kind kind, const std::string& reason, const std::vector<std::string>& parts) {
  EXPECT_EQ(d.kind, kind);
  EXPECT_EQ(d.short_reason, reason);
  for (const auto& part : parts) EXPECT_TRUE(has(d.sentence, part)) << d.sentence;
}

TEST(ConnectFailure, RefusedNamesTheBrokerAndWhatToCheck) {
  FailureFacts f;
  f.mosq_rc = MOSQ_ERR_ERRNO;
  f.sys_errno = ECONNREFUSED;
  expect_failure(describe_failure(kBroker, f), Kind::refused, "Connection refused", {"127.0.0.1:1883", "listener 1883"});
}

TEST(ConnectFailure, AuthenticationRefusedNamesTheKeys) {
  FailureFacts f;
  f.connack = 4;
  expect_failure(describe_failure(kBroker, f), Kind::auth, "bad user name or password", {"password_file"});
  f.connack = 5;
  EXPECT_EQ(describe_failure(kBroker, f).short_reason, "not authorised");
}

TEST(ConnectFailure, TlsTakesOpenSslsReasonFromTheLog) {
  FailureFacts f;
  f.mosq_rc = MOSQ_ERR_TLS;
  f.log_error = "OpenSSL Error[0]: error:0A000086:SSL routines::certificate verify failed";
  expect_failure(describe_failure({"broker.lan", 8883, true}, f), Kind::tls, "certificate verify failed",
                 {"ca_file", "'broker.lan'"});
}

TEST(ConnectFailure, DnsAndLossAndSilence) {
  FailureFacts dns;
  dns.dns_error = "Host not found (authoritative)";
  EXPECT_EQ(describe_failure({"nope.invalid", 1883, false}, dns).kind, Kind::dns);
  EXPECT_TRUE(has(describe_failure({"nope.invalid", 1883, false}, dns).sentence, "'nope.invalid'"));
  FailureFacts lost;
  lost.session = true;
  lost.mosq_rc = MOSQ_ERR_CONN_LOST;
  EXPECT_EQ(describe_failure(kBroker, lost).kind, Kind::lost);
  FailureFacts silent;
  silent.mosq_rc = MOSQ_ERR_KEEPALIVE;
  EXPECT_EQ(describe_failure(kBroker, silent).kind, Kind::timeout);
  FailureFacts closed;
  closed.mosq_rc = MOSQ_ERR_CONN_LOST;
  EXPECT_TRUE(has(describe_failure(kBroker, closed).sentence, "mqtts://127.0.0.1:1883"));
}

}  // namespace
}  // namespace pb::mqtt
