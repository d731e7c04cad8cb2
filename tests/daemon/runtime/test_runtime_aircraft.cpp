// `aircraft:` in the runtime (issue 24): per aircraft, the animations that change. The outputs
// whose animation changes rest at park until the aircraft is known, and after a switch until
// each sim value they read has come again; nothing computed with the old aircraft's animation
// is written after the switch; an aircraft the panel does not list uses the defaults; an
// output no aircraft changes goes on as it was.
#include "runtime_fixture.hpp"

namespace pb::daemon {
namespace {

using namespace std::chrono_literals;

// asi: 0..300 degrees for 0..200 kts (the C172's), the SR22's 0..300 for 0..400 kts. The servo
// maps 0..300 degrees to 1000..2000 us, park 0. rpm is the same under every aircraft.
const char* kPanel = R"(panel: t
devices:
  gauges: { driver: sim }
animations:
  asi: { anim: "ANIM_begin\nANIM_rotate 0 0 -1 0 300 0 200 sim/asi\nANIM_end" }
  rpm: { anim: "ANIM_begin\nANIM_rotate 0 0 -1 0 300 0 3000 sim/rpm\nANIM_end" }
aircraft:
  SR22:
    asi: { anim: "ANIM_begin\nANIM_rotate 0 0 -1 0 300 0 400 sim/asi\nANIM_end" }
outputs:
  - { from: asi.rotation, to: gauges/servo.asi, calibrate: [[0, 1000], [300, 2000]], park: 0 }
  - { from: rpm.rotation, to: gauges/servo.rpm, calibrate: [[0, 1000], [300, 2000]], park: 0 }
)";

constexpr double kPark = 1000.0;  // park: 0 degrees, calibrated

struct AircraftFixture : Fixture {
  std::vector<double> written(const std::string& channel) {
    std::vector<double> v;
    for (const auto& r : writes(channel)) v.push_back(r.value);
    return v;
  }
  double last(const std::string& channel) {
    const auto w = written(channel);
    return w.empty() ? -1 : w.back();
  }
  void values(double asi, double rpm) {
    const std::pair<DatarefId, double> packet[] = {{*rt->names().find("sim/asi"), asi},
                                                   {*rt->names().find("sim/rpm"), rpm}};
    rt->on_sim_values(packet);
    spin(20ms);
  }
  void start() {
    rt = make(kPanel, true);
    ASSERT_TRUE(rt);
    rt->start();
    rt->on_sim_state(true, "X-Plane answering");
    spin(20ms);
  }
};

TEST_F(AircraftFixture, BeforeTheAircraftIsKnownWhatItChangesRestsAtParkAndTheRestMoves) {
  start();
  values(100, 1500);
  EXPECT_EQ(last("servo.asi"), kPark) << "the aircraft is not known: at park";
  EXPECT_EQ(last("servo.rpm"), 1500.0) << "no aircraft changes rpm";
  rt->set_aircraft("C172");  // not listed: the default animations, once a value came since
  spin(20ms);
  EXPECT_EQ(last("servo.asi"), kPark) << "the values before the aircraft was known are not used";
  values(100, 1500);
  EXPECT_EQ(last("servo.asi"), 1500.0);
  EXPECT_EQ(guarantee(), "");
}

TEST_F(AircraftFixture, ASwitchParksWhatChangesUntilTheNextValuesAndNeverWritesTheOldAnimation) {
  start();
  rt->set_aircraft("C172");
  values(100, 1500);
  ASSERT_EQ(last("servo.asi"), 1500.0);
  const auto before = written("servo.asi").size();
  const auto rpm_before = written("servo.rpm").size();
  rt->set_aircraft("SR22");
  spin(20ms);
  EXPECT_EQ(last("servo.asi"), kPark) << "at park until a value measured under the SR22";
  EXPECT_EQ(written("servo.rpm").size(), rpm_before) << "rpm's animation did not change: untouched";
  values(100, 1500);
  EXPECT_EQ(last("servo.asi"), 1250.0) << "100 kts on the SR22's 0..400 scale";
  const auto after = written("servo.asi");
  for (std::size_t i = before; i < after.size(); ++i) EXPECT_NE(after[i], 1500.0) << "the C172's value after the switch";
  // Back to a default aircraft: park, then the default scale.
  rt->set_aircraft("C152");
  spin(20ms);
  EXPECT_EQ(last("servo.asi"), kPark);
  values(100, 1500);
  EXPECT_EQ(last("servo.asi"), 1500.0);
  EXPECT_EQ(guarantee(), "");
}

TEST_F(AircraftFixture, TheAircraftLostParksWhatItChangesAndTheSameOneBackWaitsForValues) {
  start();
  rt->set_aircraft("SR22");
  values(200, 1500);
  ASSERT_EQ(last("servo.asi"), 1500.0);
  rt->set_aircraft(std::nullopt);
  spin(20ms);
  EXPECT_EQ(last("servo.asi"), kPark);
  EXPECT_EQ(last("servo.rpm"), 1500.0);
  rt->set_aircraft("SR22");
  spin(20ms);
  EXPECT_EQ(last("servo.asi"), kPark);
  values(200, 1500);
  EXPECT_EQ(last("servo.asi"), 1500.0);
  EXPECT_EQ(guarantee(), "");
}

TEST_F(AircraftFixture, APanelWithoutAircraftIgnoresIt) {
  rt = make(R"(panel: t
devices:
  gauges: { driver: sim }
outputs:
  - { from: sim/asi, to: gauges/servo.asi, calibrate: [[0, 1000], [200, 2000]], park: 0 }
)",
            true);
  rt->start();
  rt->on_sim_state(true, "X-Plane answering");
  EXPECT_FALSE(rt->follows_aircraft());
  rt->on_sim_value("sim/asi", 100);
  spin(20ms);
  rt->set_aircraft(std::nullopt);
  spin(20ms);
  EXPECT_EQ(last("servo.asi"), 1500.0);
}

}  // namespace
}  // namespace pb::daemon
