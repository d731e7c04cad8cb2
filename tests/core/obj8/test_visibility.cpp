// R7: one visibility flag carried through the file; R4 loops on show/hide.
#include "obj8_test_util.hpp"

namespace pb::obj8::test {
namespace {

TEST(Obj8Visibility, R7_InclusiveRangeLaterWinsNotCounted) {
  Scene s(block("ANIM_hide 0 10 t\nANIM_hide 0 10 t\nANIM_show 5 5 t"));
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s.evaluate({{"t", -1}}).visible(0));
  EXPECT_FALSE(s.evaluate({{"t", 0}}).visible(0));
  EXPECT_TRUE(s.evaluate({{"t", 5}}).visible(0));  // two hides, one show: shown (not counted)
  EXPECT_FALSE(s.evaluate({{"t", 10}}).visible(0));
  EXPECT_TRUE(s.evaluate({{"t", 10.0001}}).visible(0));
}

TEST(Obj8Visibility, R7_ReversedRangeNeverMatches) {
  Scene s(block("ANIM_hide 10 0 t"));
  for (double t : {-5.0, 0.0, 5.0, 10.0, 15.0}) EXPECT_TRUE(s.evaluate({{"t", t}}).visible(0)) << t;
}

TEST(Obj8Visibility, R7_ChildStartsWithParentsFlagAtItsBegin) {
  // parent: hidden by h, then child begins (inherits hidden), then parent is shown again by s.
  Scene s("ANIM_begin\nANIM_hide 1 1 h\nANIM_begin\nANIM_end\nANIM_show 1 1 s\nANIM_begin\nANIM_end\nANIM_end\n");
  ASSERT_TRUE(s.ok()) << s.messages();
  auto ev = s.evaluate({{"h", 1}, {"s", 1}});
  EXPECT_TRUE(ev.visible(0));   // the parent's last word: shown
  EXPECT_FALSE(ev.visible(1));  // began while the parent was hidden
  EXPECT_TRUE(ev.visible(2));   // began after the show
  auto ev2 = s.evaluate({{"h", 1}, {"s", 0}});
  EXPECT_FALSE(ev2.visible(0));
  EXPECT_FALSE(ev2.visible(2));
}

TEST(Obj8Visibility, R7_ParentFlagRestoredAtAnimEnd) {
  // The child hides itself; the parent's later sibling block still starts shown.
  Scene s("ANIM_begin\nANIM_begin\nANIM_hide 0 1 t\nANIM_end\nANIM_begin\nANIM_end\nANIM_end\n");
  auto ev = s.evaluate({{"t", 0.5}});
  EXPECT_TRUE(ev.visible(0));
  EXPECT_FALSE(ev.visible(1));
  EXPECT_TRUE(ev.visible(2));
}

TEST(Obj8Visibility, R7_ChildCanShowWhatParentHid) {
  Scene s("ANIM_begin\nANIM_hide 0 1 t\nANIM_begin\nANIM_show 0 1 u\nANIM_end\nANIM_end\n");
  EXPECT_TRUE(s.evaluate({{"t", 0}, {"u", 0}}).visible(1));
  EXPECT_FALSE(s.evaluate({{"t", 0}, {"u", 2}}).visible(1));
}

TEST(Obj8Visibility, R7_TopLevelBlocksStartShown) {
  Scene s("ANIM_begin\nANIM_hide 0 1 t\nANIM_end\nANIM_begin\nANIM_end\n");
  auto ev = s.evaluate({{"t", 0}});
  EXPECT_FALSE(ev.visible(0));
  EXPECT_TRUE(ev.visible(1));
}

TEST(Obj8Visibility, R4_LoopAppliesToShowHide) {
  Scene s(block("ANIM_hide 0 1 t\nANIM_keyframe_loop 10"));
  EXPECT_FALSE(s.evaluate({{"t", 10.5}}).visible(0));
  EXPECT_TRUE(s.evaluate({{"t", 5}}).visible(0));
  EXPECT_FALSE(s.evaluate({{"t", -9.5}}).visible(0));
}

TEST(Obj8Visibility, R5_ShowHideWithoutDatarefReadsZero) {
  Scene s(block("ANIM_hide -1 0"));
  EXPECT_FALSE(s.evaluate().visible(0));
}

}  // namespace
}  // namespace pb::obj8::test
