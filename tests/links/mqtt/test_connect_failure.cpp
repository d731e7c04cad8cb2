// The sentences the log gets when the broker cannot be reached: what failed, and what to check.
#include <gtest/gtest.h>
#include <mosquitto.h>

#include <cerrno>

#include "links/mqtt/connect_failure.hpp"

namespace pb::mqtt {
namespace {

using Kind = Failure::Kind;
const BrokerAddress kBroker{"127.0.0.1", 1883, false};

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(ConnectFailure, RefusedNamesTheBrokerAndWhatToCheck) {
  FailureFacts f;
  f.mosq_rc = MOSQ_ERR_ERRNO;
  f.sys_errno = ECONNREFUSED;
  const auto d = describe_failure(kBroker, f);
  EXPECT_EQ(d.kind, Kind::refused);
  EXPECT_EQ(d.short_reason, "Connection refused");
  EXPECT_TRUE(has(d.sentence, "127.0.0.1:1883")) << d.sentence;
  EXPECT_TRUE(has(d.sentence, "listener 1883")) << d.sentence;
}

TEST(ConnectFailure, AuthenticationRefusedNamesTheKeys) {
  FailureFacts f;
  f.connack = 4;
  const auto d = describe_failure(kBroker, f);
  EXPECT_EQ(d.kind, Kind::auth);
  EXPECT_EQ(d.short_reason, "bad user name or password");
  EXPECT_TRUE(has(d.sentence, "password_file")) << d.sentence;
  f.connack = 5;
  EXPECT_EQ(describe_failure(kBroker, f).short_reason, "not authorised");
}

TEST(ConnectFailure, TlsTakesOpenSslsReasonFromTheLog) {
  FailureFacts f;
  f.mosq_rc = MOSQ_ERR_TLS;
  f.log_error = "OpenSSL Error[0]: error:0A000086:SSL routines::certificate verify failed";
  const auto d = describe_failure({"broker.lan", 8883, true}, f);
  EXPECT_EQ(d.kind, Kind::tls);
  EXPECT_EQ(d.short_reason, "certificate verify failed");
  EXPECT_TRUE(has(d.sentence, "ca_file")) << d.sentence;
  EXPECT_TRUE(has(d.sentence, "'broker.lan'")) << d.sentence;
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
