// The one lifecycle every family uses (drivers/common/device_lifecycle): what is said about a
// device's state, reconnecting with backoff, and stopping, on a real Asio loop.
#include "drivers/common/device_lifecycle.hpp"

#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <chrono>

#include "support/run_loop.hpp"

namespace pb::drivers {
namespace {

using namespace std::chrono_literals;

struct Said : DriverEvents {
  std::vector<std::pair<DeviceState, std::string>> states;
  void on_sample(ChannelId, double, Clock::time_point) override {}
  void on_state(DeviceState s, std::string_view why) override { states.emplace_back(s, std::string(why)); }
};

config::Reconnect fast() { return {10ms, 40ms}; }

TEST(DeviceLifecycle, TheFirstStateIsSaidEvenOfflineThenOnlyChanges) {
  boost::asio::io_context loop;
  Said said;
  DeviceLifecycle life("device 'stick'", fast());
  life.start(loop, &said);
  life.set_state(DeviceState::offline, "no /dev/hidraw matches");  // a device missing at start says why
  life.set_state(DeviceState::offline, "no /dev/hidraw matches");  // every retry failing alike: not again
  life.set_state(DeviceState::offline, "/dev/hidraw3: permission denied");  // a new reason is news
  life.set_state(DeviceState::online, "open on /dev/hidraw3");
  life.set_state(DeviceState::online, "open on /dev/hidraw3");
  ASSERT_EQ(said.states.size(), 3u);
  EXPECT_EQ(said.states[0], std::make_pair(DeviceState::offline, std::string("device 'stick': no /dev/hidraw matches")));
  EXPECT_EQ(said.states[1].second, "device 'stick': /dev/hidraw3: permission denied");
  EXPECT_EQ(said.states[2], std::make_pair(DeviceState::online, std::string("device 'stick': open on /dev/hidraw3")));
  EXPECT_EQ(life.state(), DeviceState::online);
}

TEST(DeviceLifecycle, RetriesAfterTheBackoffWhichDoublesUpToItsMaxAndStartsAgainWhenOpened) {
  boost::asio::io_context loop;
  Said said;
  DeviceLifecycle life("device 'can'", fast());
  life.start(loop, &said);
  int reopened = 0;
  std::function<void()> reopen = [&] {
    ++reopened;
    if (reopened < 4) life.retry_later(reopen);  // still missing: wait longer
  };
  EXPECT_EQ(life.next_delay(), 10ms);
  life.retry_later(reopen);
  life.retry_later(reopen);  // one wait at a time: the second call keeps the first
  EXPECT_TRUE(life.waiting());
  EXPECT_EQ(life.next_delay(), 20ms);
  ASSERT_TRUE(test::run_loop_until(loop, [&] { return reopened == 4; }, 10s, 1ms));
  EXPECT_EQ(life.next_delay(), 40ms) << "capped at max_ms";
  EXPECT_FALSE(life.waiting());
  EXPECT_FALSE(life.opened()) << "the first open is no reconnect";
  EXPECT_EQ(life.next_delay(), 10ms) << "open: the backoff starts again";
  EXPECT_TRUE(life.opened()) << "every later open is";
}

TEST(DeviceLifecycle, StopCancelsTheWaitSaysNothingMoreAndLeavesTheDeviceOffline) {
  boost::asio::io_context loop;
  Said said;
  DeviceLifecycle life("device 'pins'", fast());
  life.start(loop, &said);
  life.set_state(DeviceState::online, "open");
  bool reopened = false;
  life.retry_later([&] { reopened = true; });
  life.stop();
  EXPECT_EQ(life.state(), DeviceState::offline);
  life.set_state(DeviceState::online, "a late report from a worker");  // ignored after stop
  life.set_state(DeviceState::offline, "stopped");                     // a family's last word
  loop.run_for(100ms);
  EXPECT_FALSE(reopened);
  ASSERT_EQ(said.states.size(), 2u);
  EXPECT_EQ(said.states[1], std::make_pair(DeviceState::offline, std::string("device 'pins': stopped")));
}

TEST(DeviceLifecycle, ALifecycleGoneWhileWaitingIsNotTouchedByItsTimer) {
  boost::asio::io_context loop;
  bool reopened = false;
  {
    DeviceLifecycle life("device 'gone'", fast());
    life.start(loop, nullptr);
    life.retry_later([&] { reopened = true; });
  }
  loop.run_for(100ms);  // the cancelled wait's handler runs after the lifecycle is gone
  EXPECT_FALSE(reopened);
}

TEST(DeviceLifecycle, DetachedItSaysNothing) {
  boost::asio::io_context loop;
  Said said;
  DeviceLifecycle life("device 'x'", fast());
  life.start(loop, &said);
  life.detach();
  life.set_state(DeviceState::online, "open");
  EXPECT_TRUE(said.states.empty());
  EXPECT_EQ(life.state(), DeviceState::online);
}

}  // namespace
}  // namespace pb::drivers
