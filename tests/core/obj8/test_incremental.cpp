// Incremental evaluation: only blocks that read a changed dataref and the blocks nested below
// them are recomputed; the blocks whose state (frame, visibility: R9) changed are reported.
#include <algorithm>

#include "obj8_test_util.hpp"

namespace pb::obj8::test {
namespace {

std::vector<BlockIndex> sorted(std::span<const BlockIndex> s) {
  std::vector<BlockIndex> v(s.begin(), s.end());
  std::sort(v.begin(), v.end());
  return v;
}

// block 0 reads a (and has child 1, which began before 0's b-command, and child 2 after it);
// block 3 reads c; block 1 reads nothing itself.
const char* kPanel =
    "ANIM_begin\n"
    "  ANIM_rotate 0 0 1 0 90 0 1 a\n"
    "  ANIM_begin\n"
    "    ANIM_trans 1 0 0 1 0 0\n"
    "  ANIM_end\n"
    "  ANIM_hide 0.5 1 b\n"
    "  ANIM_begin\n"
    "  ANIM_end\n"
    "ANIM_end\n"
    "ANIM_begin\n"
    "  ANIM_trans 0 0 0 0 1 0 0 1 c\n"
    "ANIM_end\n";

class Obj8Incremental : public ::testing::Test {
 protected:
  Scene s{kPanel};
  DatarefId a = *s.names.find("a"), b = *s.names.find("b"), c = *s.names.find("c");
  // The scene evaluated with every dataref at 0; a test changes v and evaluates what changed.
  Evaluator ev{*s.model};
  std::vector<double> v = std::vector<double>(s.names.size(), 0.0);
  Obj8Incremental() { ev.evaluate_all(v); }
};

TEST_F(Obj8Incremental, BlocksReadingMapsDatarefsToOwnBlocks) {
  EXPECT_EQ(sorted(Evaluator(*s.model).blocks_reading(a)), (std::vector<BlockIndex>{0}));
  EXPECT_EQ(sorted(Evaluator(*s.model).blocks_reading(c)), (std::vector<BlockIndex>{3}));
  EXPECT_TRUE(Evaluator(*s.model).blocks_reading(12345).empty());
  EXPECT_TRUE(Evaluator(*s.model).blocks_reading(kNoDataref).empty());
}

TEST_F(Obj8Incremental, ParentChangeReportsItAndTheChildrenItMoves) {
  v[a] = 0.5;
  DatarefId changed[] = {a};
  EXPECT_EQ(sorted(ev.evaluate_changed(changed, v)), (std::vector<BlockIndex>{0, 1, 2}));
  EXPECT_TRUE(Near(ev.rotation_about(1, {0, 0, 1}), 45));
}

TEST_F(Obj8Incremental, CommandAfterAChildsBeginDoesNotTouchThatChild) {
  v[b] = 0.75;  // hides block 0 from line 6 on: block 2 began after it, block 1 before it
  DatarefId changed[] = {b};
  EXPECT_EQ(sorted(ev.evaluate_changed(changed, v)), (std::vector<BlockIndex>{0, 2}));
  EXPECT_FALSE(ev.visible(0));
  EXPECT_TRUE(ev.visible(1));
  EXPECT_FALSE(ev.visible(2));
}

TEST_F(Obj8Incremental, UnrelatedBlocksAreNotReported) {
  v[c] = 2;
  DatarefId changed[] = {c};
  EXPECT_EQ(sorted(ev.evaluate_changed(changed, v)), (std::vector<BlockIndex>{3}));
  EXPECT_TRUE(Near(ev.translation_along(3, {0, 1, 0}), 2));
}

TEST_F(Obj8Incremental, SameValueReportsNothing) {
  DatarefId changed[] = {a, c, b, a};
  EXPECT_TRUE(ev.evaluate_changed(changed, v).empty());
}

TEST_F(Obj8Incremental, ShowHideMatchChangeWithoutFlagChangeIsNotAStateChange) {
  Scene t(block("ANIM_hide 0 1 h\nANIM_hide 0 5 k"));  // a scene of its own: t, te, tv
  Evaluator te(*t.model);
  std::vector<double> tv(t.names.size(), 0.0);  // both match: hidden
  te.evaluate_all(tv);
  tv[*t.names.find("h")] = 3;  // the first no longer matches, the second still hides
  DatarefId changed[] = {*t.names.find("h")};
  EXPECT_TRUE(te.evaluate_changed(changed, tv).empty());
  EXPECT_FALSE(te.visible(0));
}

TEST_F(Obj8Incremental, UnknownIdsAreIgnoredAndShortValueSpansReadZero) {
  DatarefId changed[] = {kNoDataref, 999};
  EXPECT_TRUE(ev.evaluate_changed(changed, {}).empty());
  v.assign(v.size(), 1.0);
  ev.evaluate_all(v);
  DatarefId ca[] = {a};
  ev.evaluate_changed(ca, {});  // a now reads 0 (R5)
  EXPECT_TRUE(Near(ev.rotation_about(0, {0, 0, 1}), 0));
}

TEST_F(Obj8Incremental, FreshEvaluatorReadsZero) {
  Evaluator fresh(*s.model);  // evaluated once at construction, all datarefs 0
  EXPECT_TRUE(fresh.visible(0));
  EXPECT_TRUE(Near(fresh.rotation_about(0, {0, 0, 1}), 0));
}

}  // namespace
}  // namespace pb::obj8::test
