#include "io/switch_input.hpp"

#include <gtest/gtest.h>

#include "support/io_stage.hpp"

namespace pb {
namespace {

SwitchInput make(SwitchParams p) { return test::validated<SwitchInput>(std::move(p)); }

TEST(SwitchInput, MomentaryIsOnWhilePressed) {
  SwitchParams p;
  p.on = 5;
  p.off = -1;
  auto s = make(p);
  EXPECT_EQ(s.value(), -1);
  EXPECT_EQ(s.on_channel(0, 1, 0.0), 5);
  EXPECT_FALSE(s.on_channel(0, 1, 0.1));  // still pressed: no change
  EXPECT_EQ(s.on_channel(0, 0, 0.2), -1);
}

TEST(SwitchInput, FirstSampleIsAlwaysReportedSoTheSimMatchesThePanel) {
  auto s = make({});
  auto v = s.on_channel(0, 0, 0.0);  // released at connect: still reported
  ASSERT_TRUE(v);
  EXPECT_EQ(*v, 0);
}

TEST(SwitchInput, InvertMakesZeroActive) {
  SwitchParams p;
  p.invert = true;
  auto s = make(p);
  EXPECT_EQ(s.on_channel(0, 0, 0), 1);
  EXPECT_EQ(s.on_channel(0, 1, 0.1), 0);
}

TEST(SwitchInput, ToggleFlipsOnlyOnPressEdges) {
  SwitchParams p;
  p.mode = SwitchMode::toggle;
  auto s = make(p);
  EXPECT_EQ(s.on_channel(0, 0, 0.0), 0);  // state report
  EXPECT_EQ(s.on_channel(0, 1, 0.1), 1);  // press
  EXPECT_FALSE(s.on_channel(0, 1, 0.15));  // repeated pressed report: no edge
  EXPECT_FALSE(s.on_channel(0, 0, 0.2));  // release: no change
  EXPECT_EQ(s.on_channel(0, 1, 0.3), 0);  // press again
  EXPECT_FALSE(s.on_channel(0, 0, 0.4));
  EXPECT_EQ(s.on_channel(0, 1, 0.5), 1);
}

TEST(SwitchInput, TogglePressedAtConnectFlipsOnce) {
  SwitchParams p;
  p.mode = SwitchMode::toggle;
  auto s = make(p);
  EXPECT_EQ(s.on_channel(0, 1, 0.0), 1);
}

TEST(SwitchInput, ToggleFollowsTheSimValue) {
  SwitchParams p;
  p.mode = SwitchMode::toggle;
  p.on = 2;
  p.off = 0;
  auto s = make(p);
  s.on_channel(0, 0, 0);
  s.set_value(2);  // the sim switched it on
  EXPECT_EQ(s.on_channel(0, 1, 0.1), 0);  // next press turns it off
}

TEST(SwitchInput, MultiPositionActiveChannelWins) {
  SwitchParams p;
  p.mode = SwitchMode::multi;
  p.positions = {10, 20, 30};
  p.default_value = -1;
  auto s = make(p);
  ASSERT_EQ(s.channels(), 3u);
  EXPECT_EQ(s.on_channel(1, 1, 0.0), 20);
  EXPECT_EQ(s.on_channel(1, 0, 0.1), -1);  // none active: default
  EXPECT_EQ(s.on_channel(2, 1, 0.2), 30);
  EXPECT_FALSE(s.on_channel(0, 0, 0.3));
}

TEST(SwitchInput, MultiPositionMostRecentlyActivatedWinsAndOlderTakesOver) {
  SwitchParams p;
  p.mode = SwitchMode::multi;
  p.positions = {10, 20, 30};
  auto s = make(p);
  s.on_channel(0, 1, 0.0);
  EXPECT_EQ(s.on_channel(1, 1, 0.1), 20);  // make-before-break: the new one wins
  EXPECT_FALSE(s.on_channel(0, 0, 0.2));   // old contact breaks: still 20
  EXPECT_EQ(s.value(), 20);
  s.on_channel(2, 1, 0.3);
  EXPECT_EQ(s.on_channel(2, 0, 0.4), 20);  // 2 breaks, 1 still active
}

TEST(SwitchInput, MultiIgnoresOutOfRangeChannel) {
  SwitchParams p;
  p.mode = SwitchMode::multi;
  p.positions = {1, 2};
  auto s = make(p);
  EXPECT_FALSE(s.on_channel(5, 1, 0));
}

TEST(SwitchInput, AnalogHysteresis) {
  SwitchParams p;
  p.mode = SwitchMode::analog;
  p.hysteresis = {300, 700};
  auto s = make(p);
  EXPECT_EQ(s.on_channel(0, 500, 0.0), 0);  // in the band, starts off
  EXPECT_FALSE(s.on_channel(0, 699, 0.1));
  EXPECT_EQ(s.on_channel(0, 701, 0.2), 1);
  EXPECT_FALSE(s.on_channel(0, 500, 0.3));  // in the band: stays on
  EXPECT_FALSE(s.on_channel(0, 301, 0.4));
  EXPECT_EQ(s.on_channel(0, 299, 0.5), 0);
  EXPECT_FALSE(s.on_channel(0, 650, 0.6));  // stays off
}

TEST(SwitchInput, AnalogNoiseAroundAThresholdDoesNotChatter) {
  SwitchParams p;
  p.mode = SwitchMode::analog;
  p.hysteresis = {480, 520};
  auto s = make(p);
  s.on_channel(0, 600, 0);
  int reports = 0;
  for (int i = 0; i < 100; ++i)
    if (s.on_channel(0, i % 2 ? 490 : 510, 0.01 * i)) ++reports;
  EXPECT_EQ(reports, 0);
  EXPECT_EQ(s.value(), 1);
}

TEST(SwitchInput, ValidateRejectsEmptyPositionsAndReversedHysteresis) {
  SwitchParams p;
  p.mode = SwitchMode::multi;
  EXPECT_TRUE(SwitchInput::validate(p));
  p.mode = SwitchMode::analog;
  p.hysteresis = {0.7, 0.3};
  auto err = SwitchInput::validate(p);
  ASSERT_TRUE(err);
  EXPECT_NE(err->find("lo <= hi"), std::string::npos) << *err;
}

}  // namespace
}  // namespace pb
