// `panelbridge run` as a process against a fake X-Plane on 127.0.0.1: subscriptions follow the
// panel, sim values reach the recorded gauges calibrated, local datarefs and commands go out,
// reload and SIGTERM unsubscribe, silence parks and recovery slews back, a restarted X-Plane is
// resubscribed, bad packets never move an output, and a run started after a SIGKILL on the same
// local_port does not take the killed run's still streaming subscriptions for its own.
#include <cmath>
#include <limits>

#include "support/child_process.hpp"
#include "support/recording_check.hpp"
#include "xplane_panel_fixture.hpp"

namespace pb::test::xp {
namespace {

using xplane::testing::FakeXPlane;
using xplane::wire::Bytes;
using xplane::wire::RrefPair;

struct Daemon {
  Workdir w;
  fs::path cfg, out;
  std::unique_ptr<ChildProcess> p;

  void start(const std::string& yaml, const std::string& name = "p") {
    cfg = w.write(name + ".yaml", yaml);
    out = w.dir / (name + ".jsonl");
    p = std::make_unique<ChildProcess>(run_recording(cfg.string(), out.string()));
  }
  // SIGTERM, exit 0, the records of `channel` (the last one is the park written at stop).
  std::vector<Rec> stop(const std::string& channel = "servo.asi") {
    p->signal(SIGTERM);
    EXPECT_EQ(p->wait(), 0) << p->err();
    // Every run keeps the output guarantee (tests/support/recording_check).
    EXPECT_EQ(recording::describe(recording::check_recording_file(out.string())), "") << out;
    return read_records(out, channel);
  }
  std::string err() const { return p->err(); }
};

bool all_subscribed(const FakeXPlane& sim) { return subscribed_names(sim) == kSimDatarefs; }

// The last value written to a gauges channel is `v` (read while the daemon runs).
bool shows(const fs::path& out, const std::string& channel, double v) {
  const auto recs = read_records(out, channel);
  return !recs.empty() && recs.back().value == v;
}

TEST(XPlanePanelRun, SubscribesExactlyThePanelsSimDatarefsAtRateHz) {
  FakeXPlane sim;
  Daemon r;
  r.start(panel_yaml(sim.port()));
  ASSERT_TRUE(wait_until([&] { return all_subscribed(sim); })) << r.err();
  std::this_thread::sleep_for(300ms);  // the test's subject: nothing else follows in that time
  EXPECT_EQ(subscribed_names(sim), kSimDatarefs);
  for (const auto& [index, s] : sim.subscriptions()) EXPECT_EQ(s.freq, 30) << s.dataref;
  // Every request so far: a subscription of a sim dataref, each name once; the local dataref
  // (written by a switch) is never asked for.
  std::multiset<std::string> asked;
  for (const auto& q : sim.requests()) {
    EXPECT_GT(q.freq, 0) << q.dataref;
    asked.insert(q.dataref);
  }
  EXPECT_EQ(asked, (std::multiset<std::string>(kSimDatarefs.begin(), kSimDatarefs.end())));
  EXPECT_EQ(asked.count(kLanding), 0u);
  r.stop();
}

TEST(XPlanePanelRun, SimValueReachesTheGaugeAsTheCalibratedValue) {
  FakeXPlane sim;
  sim.set_value(kAirspeed, 120.0f);
  sim.set_value(kRpm, 1750.0f);
  sim.set_value(kBattery, 1.0f);
  Daemon r;
  r.start(panel_yaml(sim.port()));
  ASSERT_TRUE(wait_until([&] { return all_subscribed(sim); })) << r.err();
  const auto before = sim.data_packets_sent();
  ASSERT_TRUE(wait_until([&] { return sim.data_packets_sent() >= before + 20; }));
  ASSERT_TRUE(wait_until([&] {
    bool bat_on = false;
    for (const auto& b : read_records(r.out, "lamp.bat")) bat_on = bat_on || b.value == 1.0;
    return shows(r.out, "servo.asi", asi_us(120)) && shows(r.out, "servo.rpm", rpm_us(1750)) && bat_on;
  })) << r.err();
  auto asi = r.stop("servo.asi");
  auto rpm = read_records(r.out, "servo.rpm");
  auto bat = read_records(r.out, "lamp.bat");
  ASSERT_GE(asi.size(), 3u) << values_text(asi);
  // Parked (0 degrees) until the first data, then the calibrated value, then parked at stop.
  EXPECT_DOUBLE_EQ(asi.front().value, asi_us(0));
  EXPECT_DOUBLE_EQ(asi[asi.size() - 2].value, asi_us(120));  // 1600 us
  EXPECT_DOUBLE_EQ(asi_us(120), 1600.0);
  EXPECT_DOUBLE_EQ(asi.back().value, asi_us(0));
  ASSERT_GE(rpm.size(), 2u) << values_text(rpm);
  EXPECT_DOUBLE_EQ(rpm[rpm.size() - 2].value, rpm_us(1750));  // 1500 us
  ASSERT_GE(bat.size(), 1u);
  bool bat_on = false;
  for (const auto& b : bat) bat_on = bat_on || b.value == 1.0;
  EXPECT_TRUE(bat_on) << values_text(bat);
  EXPECT_NE(r.err().find("X-Plane link live"), std::string::npos) << r.err();
}

TEST(XPlanePanelRun, LocalSwitchSendsDrefAndButtonSendsCmnd) {
  FakeXPlane sim;
  Daemon r;
  PanelOptions o;
  o.local_inputs = true;
  r.start(panel_yaml(sim.port(), o));
  ASSERT_TRUE(wait_until([&] {
    bool dref = false;
    for (const auto& d : sim.drefs()) dref = dref || (d.dataref == kLanding && d.value == 1.0f);
    return dref && !sim.commands().empty();
  })) << r.err();
  // The test's subject: the button is released at 0.9 s and no second CMND follows.
  std::this_thread::sleep_for(500ms);
  r.stop();
  const auto drefs = sim.drefs();
  ASSERT_FALSE(drefs.empty());
  for (const auto& d : drefs) EXPECT_EQ(d.dataref, kLanding);  // sim datarefs are never written
  EXPECT_EQ(drefs.back().value, 1.0f);
  EXPECT_EQ(sim.commands(), std::vector<std::string>{kCommand});  // once per press
}

TEST(XPlanePanelRun, ReloadUnsubscribesWhatWasRemovedAndSigtermUnsubscribesAll) {
  FakeXPlane sim;
  sim.set_value(kAirspeed, 120.0f);
  Daemon r;
  r.start(panel_yaml(sim.port()));
  ASSERT_TRUE(wait_until([&] { return all_subscribed(sim); })) << r.err();
  ASSERT_TRUE(wait_until([&] { return shows(r.out, "servo.asi", asi_us(120)); })) << r.err();  // the sim's value
  const auto rpm_index = *index_of(sim, kRpm);
  const auto asi_index = *index_of(sim, kAirspeed);
  PanelOptions without_rpm;
  without_rpm.with_rpm = false;
  r.w.write("p.yaml", panel_yaml(sim.port(), without_rpm));
  r.p->signal(SIGHUP);
  ASSERT_TRUE(wait_until([&] { return subscribed_names(sim) == std::set<std::string>{kAirspeed, kBattery}; }))
      << r.err();
  ASSERT_TRUE(wait_until([&] { return r.err().find("reloaded") != std::string::npos; })) << r.err();
  std::this_thread::sleep_for(300ms);  // the test's subject: no other unsubscription follows
  std::size_t rpm_unsubscribes = 0, other_unsubscribes = 0;
  for (const auto& q : sim.requests())
    if (q.freq == 0) ++(q.index == rpm_index ? rpm_unsubscribes : other_unsubscribes);
  EXPECT_EQ(rpm_unsubscribes, 1u);
  EXPECT_EQ(other_unsubscribes, 0u);
  EXPECT_EQ(*index_of(sim, kAirspeed), asi_index) << "kept subscriptions keep their index";
  EXPECT_NE(r.err().find("reloaded"), std::string::npos) << r.err();

  const auto live = sim.subscriptions();
  const auto before = sim.requests().size();
  r.stop();
  EXPECT_TRUE(wait_until([&] { return sim.subscriptions().empty(); }));
  const auto requests = sim.requests();
  std::set<std::int32_t> freed;
  for (std::size_t i = before; i < requests.size(); ++i) {
    EXPECT_EQ(requests[i].freq, 0) << requests[i].dataref;
    freed.insert(requests[i].index);
  }
  std::set<std::int32_t> expected;
  for (const auto& [index, s] : live) expected.insert(index);
  EXPECT_EQ(freed, expected);
  // The kept gauge stays on the sim's value through the reload: no dip to the park or to 0.
  const auto asi = read_records(r.out, "servo.asi");
  std::size_t first = 0;
  while (first < asi.size() && asi[first].value != asi_us(120)) ++first;
  ASSERT_LT(first, asi.size()) << values_text(asi);
  for (std::size_t i = first; i + 1 < asi.size(); ++i) EXPECT_EQ(asi[i].value, asi_us(120)) << values_text(asi);
}

TEST(XPlanePanelRun, ReloadWithANewRateReplacesTheLinkAndResubscribesAtThatRate) {
  FakeXPlane sim;
  Daemon r;
  r.start(panel_yaml(sim.port()));
  ASSERT_TRUE(wait_until([&] { return all_subscribed(sim); })) << r.err();
  std::set<std::int32_t> old_indices;
  for (const auto& [index, s] : sim.subscriptions()) old_indices.insert(index);
  std::string yaml = panel_yaml(sim.port());
  yaml.replace(yaml.find("rate_hz: 30"), 11, "rate_hz: 20");
  r.w.write("p.yaml", yaml);
  r.p->signal(SIGHUP);
  auto all_at_20 = [&] {
    const auto subs = sim.subscriptions();
    if (subscribed_names(sim) != kSimDatarefs) return false;
    // (A new link numbers its subscriptions from 0 again, from a new socket: X-Plane keeps
    // subscriptions per client address, so the indices may repeat.)
    for (const auto& [index, s] : subs)
      if (s.freq != 20) return false;
    return true;
  };
  ASSERT_TRUE(wait_until(all_at_20)) << r.err();
  std::set<std::int32_t> unsubscribed;
  for (const auto& q : sim.requests())
    if (q.freq == 0) unsubscribed.insert(q.index);
  EXPECT_EQ(unsubscribed, old_indices) << "the old link let go of everything it had";
  EXPECT_NE(r.err().find("reloaded"), std::string::npos) << r.err();
  r.stop();
}

// First index i >= from with value v (within 1e-6), or npos.
std::size_t find_value(const std::vector<Rec>& recs, double v, std::size_t from) {
  for (std::size_t i = from; i < recs.size(); ++i)
    if (std::abs(recs[i].value - v) < 1e-6) return i;
  return std::string::npos;
}

TEST(XPlanePanelRun, SilenceParksAndReturningDataSlewsBack) {
  FakeXPlane sim;
  sim.set_value(kAirspeed, 120.0f);
  sim.set_value(kRpm, 1750.0f);
  Daemon r;
  PanelOptions o;
  o.asi_extra = ", slew: 600";  // degrees per second: 180 degrees in 0.3 s
  r.start(panel_yaml(sim.port(), o));
  ASSERT_TRUE(wait_until([&] { return all_subscribed(sim); })) << r.err();
  ASSERT_TRUE(wait_until([&] {
    return shows(r.out, "servo.asi", asi_us(120)) && shows(r.out, "servo.rpm", rpm_us(1750));
  })) << r.err();
  sim.pause_data(true);
  // Stale after 1 s, then 0.3 s to the park.
  ASSERT_TRUE(wait_until([&] { return shows(r.out, "servo.asi", asi_us(0)); })) << r.err();
  sim.pause_data(false);
  // Resubscribed, data flows, 0.3 s back.
  ASSERT_TRUE(wait_until([&] { return shows(r.out, "servo.asi", asi_us(120)); })) << r.err();
  auto asi = r.stop("servo.asi");
  auto rpm = read_records(r.out, "servo.rpm");
  const double value = asi_us(120), park = asi_us(0);
  const auto up = find_value(asi, value, 0);
  ASSERT_NE(up, std::string::npos) << values_text(asi);
  const auto parked = find_value(asi, park, up);
  ASSERT_NE(parked, std::string::npos) << "parked while stale: " << values_text(asi);
  const auto back = find_value(asi, value, parked);
  ASSERT_NE(back, std::string::npos) << "back when data returned: " << values_text(asi);
  EXPECT_GT(back - parked, 3u) << "slewed back, not jumped: " << values_text(asi);
  EXPECT_GT(parked - up, 3u) << "slewed to the park: " << values_text(asi);
  for (std::size_t i = parked + 1; i <= back; ++i) EXPECT_GT(asi[i].value, asi[i - 1].value) << i;
  for (std::size_t i = 1; i + 1 < asi.size(); ++i) {
    const double dt = asi[i].t - asi[i - 1].t;
    EXPECT_LE(std::abs(asi[i].value - asi[i - 1].value), 1000.0 / 300.0 * 600.0 * (dt + 0.01) + 1e-6) << i;
  }
  EXPECT_NE(r.err().find("X-Plane link stale"), std::string::npos) << r.err();
  // on_stale: hold: the rpm gauge stays where it was through the silence (parked only at stop).
  const auto rpm_up = find_value(rpm, rpm_us(1750), 0);
  ASSERT_NE(rpm_up, std::string::npos) << values_text(rpm);
  for (std::size_t i = rpm_up; i + 1 < rpm.size(); ++i) EXPECT_DOUBLE_EQ(rpm[i].value, rpm_us(1750)) << i;
}

TEST(XPlanePanelRun, SurvivesAnXPlaneRestartThatForgetsEverySubscription) {
  FakeXPlane sim;
  sim.set_value(kAirspeed, 120.0f);
  Daemon r;
  r.start(panel_yaml(sim.port()));
  ASSERT_TRUE(wait_until([&] { return all_subscribed(sim); })) << r.err();
  ASSERT_TRUE(wait_until([&] { return shows(r.out, "servo.asi", asi_us(120)); })) << r.err();
  std::set<std::int32_t> old_indices;
  for (const auto& [index, s] : sim.subscriptions()) old_indices.insert(index);
  sim.restart();
  sim.set_value(kAirspeed, 60.0f);
  ASSERT_TRUE(wait_until([&] { return all_subscribed(sim); }, 15s)) << r.err();
  for (const auto& [index, s] : sim.subscriptions()) EXPECT_EQ(old_indices.count(index), 0u) << "fresh index";
  const auto before = sim.data_packets_sent();
  ASSERT_TRUE(wait_until([&] { return sim.data_packets_sent() >= before + 20; }));
  ASSERT_TRUE(wait_until([&] { return shows(r.out, "servo.asi", asi_us(60)); })) << r.err();
  auto asi = r.stop();
  const auto first = find_value(asi, asi_us(120), 0);
  ASSERT_NE(first, std::string::npos) << values_text(asi);
  const auto parked = find_value(asi, asi_us(0), first);
  ASSERT_NE(parked, std::string::npos) << values_text(asi);
  ASSERT_GE(asi.size(), 2u);
  EXPECT_DOUBLE_EQ(asi[asi.size() - 2].value, asi_us(60)) << "values flow again: " << values_text(asi);
}

// SIGKILL leaves nothing unsubscribed: X-Plane keeps streaming the killed run's subscriptions
// to its port. The run started again there (a fixed local_port) must not take them for its
// own. With indices from 0 in every run it did: the new run's battery lamp (its index 1) lit
// with the killed run's rpm (index 1) until X-Plane took the new subscriptions.
TEST(XPlanePanelRun, AfterASigkillTheKilledRunsStreamIsNotTakenForTheNextRunsValues) {
  FakeXPlane sim;
  sim.set_value(kAirspeed, 120.0f);
  sim.set_value(kRpm, 1750.0f);
  sim.set_value(kBattery, 0.0f);
  const std::string local_port = std::to_string(free_udp_port());
  auto on_local_port = [&](std::string y) {
    const std::string key = "stale_after: 1 }";
    y.replace(y.find(key), key.size(), "stale_after: 1, local_port: " + local_port + " }");
    return y;
  };
  Daemon killed;
  killed.start(on_local_port(panel_yaml(sim.port())));
  ASSERT_TRUE(wait_until([&] { return all_subscribed(sim); })) << killed.err();
  ASSERT_TRUE(wait_until([&] {
    const auto rpm = read_records(killed.out, "servo.rpm");
    return !rpm.empty() && rpm.back().value == rpm_us(1750);
  })) << killed.err();
  const auto old = sim.subscriptions();
  killed.p->signal(SIGKILL);
  EXPECT_EQ(killed.p->wait(), 128 + SIGKILL);

  // X-Plane busy (or not yet found): the next run's requests wait while the old stream flows.
  sim.hold_requests(true);
  const auto requests_before = sim.requests().size();
  Daemon next;
  PanelOptions without_rpm;
  without_rpm.with_rpm = false;
  next.start(on_local_port(panel_yaml(sim.port(), without_rpm)), "next");
  ASSERT_TRUE(wait_until([&] { return sim.requests().size() >= requests_before + 2; })) << next.err();
  const auto packets = sim.data_packets_sent();
  ASSERT_TRUE(wait_until([&] { return sim.data_packets_sent() >= packets + 30; }));  // half a second of it
  sim.hold_requests(false);
  ASSERT_TRUE(wait_until([&] {
    return shows(next.out, "servo.asi", asi_us(120)) && !read_records(next.out, "lamp.bat").empty();
  })) << next.err();
  // The test's subject: the killed run's stream flows on meanwhile and is not taken.
  std::this_thread::sleep_for(300ms);
  const auto requests = sim.requests();
  for (std::size_t i = requests_before; i < requests.size(); ++i)
    EXPECT_EQ(old.count(requests[i].index), 0u) << requests[i].dataref << " under the killed run's index "
                                                << requests[i].index;
  const auto asi = next.stop();
  for (const auto& r : asi) EXPECT_TRUE(r.value == asi_us(0) || r.value == asi_us(120)) << values_text(asi);
  const auto bat = read_records(next.out, "lamp.bat");
  ASSERT_FALSE(bat.empty());
  for (const auto& r : bat) EXPECT_EQ(r.value, 0.0) << "the battery is off: " << values_text(bat);
}

// A flood from X-Plane's own address (full packets of 183 pairs, far faster than any frame
// rate, more than the socket buffer holds): the loop goes on serving (a reload sent during the
// flood is carried out while it lasts), every value shown is one that was sent, and once the
// flood ends the gauge shows the sim's value again.
TEST(XPlanePanelRun, AFloodOfPacketsLeavesTheLoopServingAndEndsOnTheSimsValue) {
  FakeXPlane sim;
  sim.set_value(kAirspeed, 120.0f);
  Daemon r;
  r.start(panel_yaml(sim.port()));
  ASSERT_TRUE(wait_until([&] { return all_subscribed(sim); })) << r.err();
  ASSERT_TRUE(wait_until([&] {
    const auto a = read_records(r.out, "servo.asi");
    return !a.empty() && a.back().value == asi_us(120);
  })) << r.err();
  const auto asi = *index_of(sim, kAirspeed);
  std::vector<Bytes> packets;
  for (int k = 0; k < 10; ++k)
    packets.push_back(xplane::wire::encode_rref_response(std::vector<RrefPair>(183, RrefPair{asi, 10.0f * float(k)})));
  sim.pause_data(true);  // only the flood speaks
  bool reloaded = false;
  std::size_t sent = 0;
  const auto until = std::chrono::steady_clock::now() + 60s;
  while (!reloaded && std::chrono::steady_clock::now() < until) {
    for (int i = 0; i < 500; ++i) sim.send_to_client(packets[sent++ % packets.size()]);
    if (sent == 5000) r.p->signal(SIGHUP);
    if (sent > 5000) reloaded = r.err().find("reloaded") != std::string::npos;
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_TRUE(reloaded) << "the reload was not carried out during " << sent << " packets\n" << r.err();
  sim.set_value(kAirspeed, 150.0f);
  sim.pause_data(false);
  ASSERT_TRUE(wait_until([&] {
    const auto a = read_records(r.out, "servo.asi");
    return !a.empty() && a.back().value == asi_us(150);
  })) << r.err();
  const auto recs = r.stop();
  // Every value sent (0..90 kts in tens, 120, 150) and park (0 kts) is a multiple of 10 kts:
  // 50 us on the gauge.
  for (const auto& rec : recs) EXPECT_NEAR(std::fmod(rec.value - 1000.0, 50.0), 0.0, 1e-6) << rec.value << " was never sent";
  std::cout << "flood: " << sent << " packets of 183 pairs\n";
}

TEST(XPlanePanelRun, BadPacketsAndAForeignSenderNeverMoveAnOutput) {
  FakeXPlane sim;
  sim.set_value(kAirspeed, 120.0f);
  sim.set_value(kRpm, 1750.0f);
  Daemon r;
  r.start(panel_yaml(sim.port()));
  ASSERT_TRUE(wait_until([&] { return all_subscribed(sim); })) << r.err();
  ASSERT_TRUE(wait_until([&] {
    return shows(r.out, "servo.asi", asi_us(120)) && shows(r.out, "servo.rpm", rpm_us(1750));
  })) << r.err();
  const auto asi = *index_of(sim, kAirspeed), rpm = *index_of(sim, kRpm);
  constexpr float kPoison = 50.0f;  // 1250 us on either gauge if it got through
  auto good = [&](std::vector<RrefPair> pairs) { return xplane::wire::encode_rref_response(pairs); };
  std::vector<std::pair<Bytes, bool>> bad;  // bytes, from the foreign socket
  {
    Bytes b = good({{asi, kPoison}, {rpm, kPoison}});
    std::copy_n("DATA", 4, b.begin());
    bad.push_back({b, false});
  }
  bad.push_back({Bytes{'R', 'R', 'E'}, false});
  {
    Bytes b = good({{asi, kPoison}, {rpm, kPoison}});
    b.pop_back();
    bad.push_back({b, false});
  }
  bad.push_back({good(std::vector<RrefPair>(184, RrefPair{asi, kPoison})), false});
  {
    Bytes b = good({{asi, kPoison}});
    b.resize(3000, 0);
    bad.push_back({b, false});
  }
  bad.push_back({good({{asi, std::numeric_limits<float>::quiet_NaN()}}), false});
  bad.push_back({good({{asi, std::numeric_limits<float>::infinity()}}), false});
  bad.push_back({good({{-1, kPoison}}), false});
  bad.push_back({good({{asi + 1000, kPoison}, {rpm + 1000, kPoison}}), false});  // unknown indices
  bad.push_back({good({{asi, kPoison}, {rpm, kPoison}}), true});                 // right data, wrong sender
  for (int round = 0; round < 20; ++round) {
    for (const auto& [bytes, foreign] : bad) {
      if (foreign) sim.send_foreign(bytes);
      else sim.send_to_client(bytes);
    }
    std::this_thread::sleep_for(25ms);
  }
  std::this_thread::sleep_for(500ms);  // the test's subject: what was sent moves nothing meanwhile
  auto asi_recs = r.stop("servo.asi");
  auto rpm_recs = read_records(r.out, "servo.rpm");
  ASSERT_FALSE(asi_recs.empty());
  ASSERT_FALSE(rpm_recs.empty());
  for (const auto& x : asi_recs)
    EXPECT_TRUE(x.value == asi_us(0) || x.value == asi_us(120)) << values_text(asi_recs);
  for (const auto& x : rpm_recs)
    EXPECT_TRUE(x.value == rpm_us(0) || x.value == rpm_us(1750)) << values_text(rpm_recs);
  EXPECT_EQ(r.err().find("X-Plane link stale"), std::string::npos) << r.err();
}

}  // namespace
}  // namespace pb::test::xp
