// MqttLink surviving what real cockpits do: the broker killed and back, a panel's daemon killed
// (its Last Will), a broker that is not there yet, a refused password, TLS with the right CA and
// with the wrong one.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>

#include "share_harness.hpp"

namespace pb::mqtt::testing {
namespace {

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(LinkRecovery, TheBrokerLostMakesTakesStaleOnceAndItsReturnFreshAgain) {
  PB_REQUIRE_MOSQUITTO();
  MosquittoBroker broker;
  ASSERT_TRUE(broker.start()) << broker.log();
  boost::asio::io_context io;
  SharePair share(io, broker.port());
  ASSERT_TRUE(share.lamp_delivered(io));
  auto& [a, b] = share;
  broker.kill9();
  ASSERT_TRUE(run_until(io, [&] { return b.rec.stale_count(0) == 1 && !b.link->connected() && !a.link->connected(); }));
  EXPECT_TRUE(has(b.rec.last_state(), "lost the MQTT broker at 127.0.0.1:" + std::to_string(broker.port())))
      << b.rec.last_state();
  // While it is away, every attempt fails; the state line says when the next one is.
  ASSERT_TRUE(run_until(io, [&] { return b.link->counters().connect_failures >= 2; }));
  EXPECT_TRUE(has(b.link->state_text(), "retry in")) << b.link->state_text();
  EXPECT_TRUE(has(b.link->state_text(), "Connection refused")) << b.link->state_text();
  EXPECT_EQ(b.rec.stale_count(0), 1) << "stale once per outage";
  const int downs = b.rec.down_count();
  // The same number comes back: fresh again only because a re-sent it after reconnecting
  // (persistence is off: the restarted broker holds nothing).
  ASSERT_TRUE(broker.start()) << broker.log();
  ASSERT_TRUE(run_until(io, [&] { return b.link->take_info(0).fresh && b.link->connected(); })) << b.link->state_text();
  EXPECT_EQ(b.rec.values.size(), 2u);  // 1, then 1 again after the outage
  EXPECT_EQ(b.rec.values.back().second, 1);
  EXPECT_EQ(b.rec.down_count(), downs);  // connected again without another complaint
  EXPECT_GE(b.link->counters().reconnects, 1u);
  EXPECT_EQ(b.rec.connected, 2);
}

TEST(LinkRecovery, AKilledPanelsWillMakesWhatItGaveStale) {
  PB_REQUIRE_MOSQUITTO();
  MosquittoBroker broker;
  ASSERT_TRUE(broker.start()) << broker.log();
  boost::asio::io_context io;
  Panel b(io, config_for(broker.port()), "b", {}, {"cockpit/lamp_test"});
  b.link->start();
  test::ChildProcess peer({PB_SHARE_PEER, std::to_string(broker.port()), "overhead", "cockpit/lamp_test", "1"});
  ASSERT_TRUE(run_until(io, [&] { return b.rec.has(0, 1) && b.link->take_info(0).publisher == "overhead"; }))
      << peer.err();
  peer.signal(SIGKILL);  // no DISCONNECT, no "offline" of its own: the broker publishes its will
  ASSERT_TRUE(run_until(io, [&] { return b.rec.stale_count(0) == 1; }));
  EXPECT_FALSE(b.link->take_info(0).fresh);
  EXPECT_TRUE(b.link->connected());
}

TEST(LinkRecovery, AKilledPanelsLeftoverValueIsNeverTakenAndItsRestartClearsIt) {
  PB_REQUIRE_MOSQUITTO();
  MosquittoBroker broker;
  ASSERT_TRUE(broker.start()) << broker.log();
  RawClient raw(broker.port());
  ASSERT_TRUE(raw.connect());
  ASSERT_TRUE(raw.subscribe("panelbridge/#"));
  {
    test::ChildProcess peer({PB_SHARE_PEER, std::to_string(broker.port()), "overhead", "cockpit/lamp_test", "1"});
    ASSERT_TRUE(raw.wait_for([](const auto& ms) {
      for (const auto& m : ms)
        if (m.topic == "panelbridge/cockpit/lamp_test" && m.payload == "1") return true;
      return false;
    })) << peer.err();  // (the peer runs its own loop)
    peer.signal(SIGKILL);
    ASSERT_TRUE(raw.wait_for([](const auto& ms) {
      return !ms.empty() && ms.back().topic == "panelbridge/$panel/overhead/status" && ms.back().payload == "offline";
    }));
  }
  // The value is still retained at the broker, from a panel that is gone: a panel started now
  // must not take it for a current one.
  boost::asio::io_context io;
  Panel b(io, config_for(broker.port()), "b", {}, {"cockpit/lamp_test"});
  b.link->start();
  ASSERT_TRUE(run_until(io, [&] { return b.link->counters().ignored >= 1; }));
  EXPECT_TRUE(b.rec.values.empty());
  EXPECT_FALSE(b.link->take_info(0).fresh);
  EXPECT_EQ(b.link->take_info(0).publisher, "overhead");
  // The panel comes back without a value yet: it clears its leftover, and nothing becomes fresh.
  test::ChildProcess again({PB_SHARE_PEER, std::to_string(broker.port()), "overhead", "cockpit/lamp_test", "-"});
  const auto before = raw.on("panelbridge/cockpit/lamp_test").size();
  ASSERT_TRUE(run_until(io, [&] {
    const auto ms = raw.on("panelbridge/cockpit/lamp_test");
    return ms.size() > before && ms.back().payload.empty();
  })) << again.err();
  ASSERT_TRUE(run_until(io, [&] { return b.link->counters().connects == 1 && b.link->connected(); }));
  run_for(io, std::chrono::milliseconds(200));
  EXPECT_TRUE(b.rec.values.empty());
}

TEST(LinkRecovery, ABrokerNotThereYetIsSaidOnceAndConnectedToWhenItComes) {
  PB_REQUIRE_MOSQUITTO();
  MosquittoBroker broker;  // configured, not started
  boost::asio::io_context io;
  Panel b(io, config_for(broker.port()), "b", {}, {"cockpit/lamp_test"});
  ASSERT_EQ(b.link->start(), std::nullopt);
  ASSERT_TRUE(run_until(io, [&] { return b.link->counters().connect_failures >= 3; }));
  EXPECT_EQ(b.rec.down_count(), 1) << "once per streak";
  EXPECT_TRUE(has(b.rec.last_state(), "Connection refused")) << b.rec.last_state();
  EXPECT_TRUE(has(b.rec.last_state(), "listener " + std::to_string(broker.port()))) << b.rec.last_state();
  EXPECT_TRUE(has(b.link->state_text(), "connecting to 127.0.0.1:" + std::to_string(broker.port()) + " (retry in"))
      << b.link->state_text();
  ASSERT_TRUE(broker.start()) << broker.log();
  ASSERT_TRUE(run_until(io, [&] { return b.link->connected(); })) << b.link->state_text();
  EXPECT_TRUE(b.rec.states.back().first);
}

TEST(LinkRecovery, APortThatNeverAnswersIsGivenUpAfterTheKeepalive) {
  // A listening socket nobody accepts from: the kernel completes the TCP handshake, then silence.
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(s, 8), 0);
  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  boost::asio::io_context io;
  Panel b(io, config_for(ntohs(a.sin_port)), "b", {}, {"cockpit/x"});  // keepalive 5 s
  b.link->start();
  ASSERT_TRUE(run_until(
      io, [&] { return b.rec.down_count() == 1; }, std::chrono::seconds(30)));
  EXPECT_TRUE(has(b.rec.last_state(), "no answer from the MQTT broker at 127.0.0.1:")) << b.rec.last_state();
  EXPECT_EQ(b.link->counters().connect_failures, 1u);
  EXPECT_FALSE(b.link->connected());
  b.link->stop();
  ::close(s);
}

TEST(LinkRecovery, ANameIsLookedUpAndAnUnknownOneSaysSo) {
  PB_REQUIRE_MOSQUITTO();
  MosquittoBroker broker;
  ASSERT_TRUE(broker.start()) << broker.log();
  boost::asio::io_context io;
  ShareConfig cfg = config_for(broker.port());
  cfg.broker.host = "localhost";
  Panel b(io, cfg, "b", {}, {"cockpit/x"});
  b.link->start();
  ASSERT_TRUE(run_until(io, [&] { return b.link->connected(); })) << b.link->state_text();
  ShareConfig bad = config_for(broker.port());
  bad.broker.host = "no-such-broker.invalid";
  Panel c(io, bad, "c", {}, {"cockpit/x"});
  c.link->start();
  ASSERT_TRUE(run_until(io, [&] { return c.rec.down_count() == 1; }));
  EXPECT_TRUE(has(c.rec.last_state(), "cannot resolve the MQTT broker's host 'no-such-broker.invalid'"))
      << c.rec.last_state();
}

TEST(LinkRecovery, APasswordTheBrokerKnowsConnectsAndAWrongOneIsSaidOnce) {
  PB_REQUIRE_MOSQUITTO();
  MosquittoBroker broker({.password = true});
  if (!broker.setup_error().empty()) PB_SKIP_OR_FAIL(broker.setup_error());
  ASSERT_TRUE(broker.start()) << broker.log();
  boost::asio::io_context io;
  ShareConfig good = config_for(broker.auth_port());
  good.username = MosquittoBroker::kUser;
  good.password_file = broker.client_password_file();  // "secret\n": the newline is not part of it
  Panel a(io, good, "a", {}, {});
  ASSERT_EQ(a.link->start(), std::nullopt);
  ShareConfig wrong = good;
  wrong.password_file = broker.client_password_file("guess");
  Panel b(io, wrong, "b", {}, {});
  ASSERT_EQ(b.link->start(), std::nullopt);
  ShareConfig anonymous = config_for(broker.auth_port());
  Panel c(io, anonymous, "c", {}, {});
  ASSERT_EQ(c.link->start(), std::nullopt);
  ASSERT_TRUE(run_until(io, [&] {
    return a.link->connected() && b.link->counters().connect_failures >= 3 && c.rec.down_count() >= 1;
  })) << b.link->state_text();
  EXPECT_EQ(b.rec.down_count(), 1) << "once per streak";
  EXPECT_TRUE(has(b.rec.last_state(), "refused the connection")) << b.rec.last_state();
  EXPECT_TRUE(has(b.rec.last_state(), "password_file")) << b.rec.last_state();
  EXPECT_TRUE(has(c.rec.last_state(), "refused the connection")) << c.rec.last_state();
}

TEST(LinkRecovery, StartRefusesAPasswordFileOthersCanRead) {
  PB_REQUIRE_MOSQUITTO();
  MosquittoBroker broker;
  boost::asio::io_context io;
  ShareConfig cfg = config_for(broker.port());
  cfg.username = "panel";
  cfg.password_file = broker.client_password_file();
  ::chmod(cfg.password_file.c_str(), 0644);
  Panel a(io, cfg, "a", {}, {});
  const auto why = a.link->start();
  ASSERT_TRUE(why);
  EXPECT_TRUE(has(*why, "0644")) << *why;
  EXPECT_TRUE(has(*why, "chmod 600 " + cfg.password_file)) << *why;
  EXPECT_FALSE(a.link->connected());
  EXPECT_EQ(a.link->state_text(), "stopped");
}

TEST(LinkRecovery, TlsWithTheBrokersCaCarriesValues) {
  PB_REQUIRE_MOSQUITTO();
  MosquittoBroker broker({.tls = true});
  if (!broker.setup_error().empty()) PB_SKIP_OR_FAIL("TLS tests need a CA: " << broker.setup_error());
  ASSERT_TRUE(broker.start()) << broker.log();
  boost::asio::io_context io;
  ShareConfig cfg = config_for(broker.tls_port());
  cfg.broker = {"localhost", broker.tls_port(), true};  // the certificate names localhost
  cfg.ca_file = broker.ca_file();
  Panel a(io, cfg, "a", {"cockpit/lamp_test"}, {});
  Panel b(io, cfg, "b", {}, {"cockpit/lamp_test"});
  ASSERT_EQ(a.link->start(), std::nullopt);
  ASSERT_EQ(b.link->start(), std::nullopt);
  a.link->publish(0, 0.5);
  ASSERT_TRUE(run_until(io, [&] { return b.rec.has(0, 0.5); })) << b.link->state_text() << "\n" << broker.log();
  EXPECT_TRUE(has(b.link->state_text(), "connected to mqtts://localhost:")) << b.link->state_text();
}

TEST(LinkRecovery, TlsWithTheWrongCaIsSaidOnceWithWhatToCheck) {
  PB_REQUIRE_MOSQUITTO();
  MosquittoBroker broker({.tls = true});
  if (!broker.setup_error().empty()) PB_SKIP_OR_FAIL("TLS tests need a CA: " << broker.setup_error());
  ASSERT_TRUE(broker.start()) << broker.log();
  boost::asio::io_context io;
  ShareConfig cfg = config_for(broker.tls_port());
  cfg.broker = {"localhost", broker.tls_port(), true};
  cfg.ca_file = broker.other_ca_file();
  Panel b(io, cfg, "b", {}, {"cockpit/lamp_test"});
  ASSERT_EQ(b.link->start(), std::nullopt);
  ASSERT_TRUE(run_until(io, [&] { return b.link->counters().connect_failures >= 2; })) << b.link->state_text();
  EXPECT_EQ(b.rec.down_count(), 1);
  EXPECT_TRUE(has(b.rec.last_state(), "certificate verify failed")) << b.rec.last_state();
  EXPECT_TRUE(has(b.rec.last_state(), "ca_file")) << b.rec.last_state();
  // A TLS client on the plain port, and a plain one on the TLS port, are told apart too.
  ShareConfig plain_on_tls = config_for(broker.tls_port());
  Panel c(io, plain_on_tls, "c", {}, {});
  c.link->start();
  ASSERT_TRUE(run_until(io, [&] { return c.rec.down_count() == 1; })) << c.link->state_text();
  EXPECT_TRUE(has(c.rec.last_state(), "mqtts://")) << c.rec.last_state();
}

TEST(LinkRecovery, StartRefusesACaFileItCannotRead) {
  PB_REQUIRE_MOSQUITTO();
  MosquittoBroker broker;
  boost::asio::io_context io;
  ShareConfig cfg = config_for(broker.port());
  cfg.broker.tls = true;
  cfg.ca_file = broker.dir() + "/absent.crt";
  Panel a(io, cfg, "a", {}, {});
  const auto why = a.link->start();
  ASSERT_TRUE(why);
  EXPECT_TRUE(has(*why, "cannot read ca_file " + cfg.ca_file)) << *why;
}

}  // namespace
}  // namespace pb::mqtt::testing
