// HeldCommand: a held command begins only on a press this panel saw start, after a release.
#include "io/held_command.hpp"

#include <gtest/gtest.h>

namespace pb {
namespace {

using A = HeldCommand::Action;

TEST(HeldCommand, PressBeginsReleaseEnds) {
  HeldCommand h;
  EXPECT_EQ(h.on_sample(false), A::none);  // the idle report at power-on
  EXPECT_EQ(h.on_sample(true), A::begin);
  EXPECT_TRUE(h.holding());
  EXPECT_EQ(h.on_sample(true), A::none);   // a repeated report of the held key
  EXPECT_EQ(h.on_sample(false), A::end);
  EXPECT_FALSE(h.holding());
  EXPECT_EQ(h.on_sample(false), A::none);
  EXPECT_EQ(h.on_sample(true), A::begin);  // and again
}

TEST(HeldCommand, AtPowerOnTheFirstPressBegins) {
  // A board that reports only changes sends the press first: nothing was held before it.
  HeldCommand h;
  EXPECT_EQ(h.on_sample(true), A::begin);
}

TEST(HeldCommand, AnOutageEndsTheHoldAndTheKeyStillHeldDoesNotBeginAgain) {
  HeldCommand h;
  h.on_sample(true);
  EXPECT_EQ(h.outage(), A::end);           // the device was unplugged with the key held
  EXPECT_EQ(h.on_sample(true), A::none);   // it is back, the key still held: no crank
  EXPECT_EQ(h.on_sample(false), A::none);  // released ...
  EXPECT_EQ(h.on_sample(true), A::begin);  // ... and pressed again
}

TEST(HeldCommand, AnOutageWithoutAHoldEndsNothing) {
  HeldCommand h;
  EXPECT_EQ(h.outage(), A::none);
  EXPECT_FALSE(h.armed());
}

TEST(HeldCommand, ALostLinkNeedsAReleaseBeforeTheNextBegin) {
  HeldCommand h;
  h.on_sample(true);
  h.lost();                                // X-Plane restarted: it let go of the command
  EXPECT_FALSE(h.holding());
  EXPECT_EQ(h.on_sample(true), A::none);   // the link is back, the key still held
  EXPECT_EQ(h.on_sample(false), A::none);  // no end: nothing is held
  EXPECT_EQ(h.on_sample(true), A::begin);
}

TEST(HeldCommand, ARefusedBeginIsNotRetriedWhileTheKeyIsHeld) {
  HeldCommand h;
  EXPECT_EQ(h.on_sample(true), A::begin);
  h.refused();                             // the Web API was not connected
  EXPECT_EQ(h.on_sample(true), A::none);   // it connects now: the starter must not crank
  EXPECT_EQ(h.on_sample(false), A::none);
  EXPECT_EQ(h.on_sample(true), A::begin);
}

TEST(HeldCommand, AReloadStartsDisarmed) {
  HeldCommand h(/*armed=*/false);
  EXPECT_EQ(h.on_sample(true), A::none);   // the key was held across the reload, never begun
  EXPECT_EQ(h.on_sample(false), A::none);
  EXPECT_EQ(h.on_sample(true), A::begin);
}

TEST(HeldCommand, AnAdoptedHoldEndsAtTheFirstReleaseAndIsNotBegunAgain) {
  HeldCommand held_on(false), let_go(false);
  held_on.adopt();
  let_go.adopt();
  EXPECT_EQ(held_on.on_sample(true), A::none);  // still held: X-Plane holds it on
  EXPECT_TRUE(held_on.holding());
  EXPECT_EQ(held_on.on_sample(false), A::end);
  EXPECT_EQ(let_go.on_sample(false), A::end);   // released during the reload
}

}  // namespace
}  // namespace pb
