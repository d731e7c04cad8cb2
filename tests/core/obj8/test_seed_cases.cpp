// The table "Cases the seed shows" of animation-semantics.md, one test per row.
#include "obj8_test_util.hpp"

namespace pb::obj8::test {
namespace {

const char* kTwelveKeys =
    "ANIM_rotate_begin 0 1 0 t\n"
    "ANIM_rotate_key 0 0\nANIM_rotate_key 5 180\nANIM_rotate_key 10 270\nANIM_rotate_key 15 315\n"
    "ANIM_rotate_key 20 337\nANIM_rotate_key 30 360\nANIM_rotate_key 35 360\nANIM_rotate_key 40 337\n"
    "ANIM_rotate_key 45 315\nANIM_rotate_key 50 270\nANIM_rotate_key 55 180\nANIM_rotate_key 60 0\n";

// R1 R3
TEST(Obj8SeedCases, R1_Rotate0To360Over10_t1_Is36) { EXPECT_TRUE(Near(value_of("ANIM_rotate 0 1 0 0 360 0 10 t", 1).x, 36)); }

// R3: extrapolation below v1, and above v2
TEST(Obj8SeedCases, R3_Rotate45To81_t0_1_3) {
  EXPECT_TRUE(Near(value_of("ANIM_rotate 0 1 0 45 81 1 2 t", 0).x, 9));
  EXPECT_TRUE(Near(value_of("ANIM_rotate 0 1 0 45 81 1 2 t", 1).x, 45));
  EXPECT_TRUE(Near(value_of("ANIM_rotate 0 1 0 45 81 1 2 t", 3).x, 117));
}

TEST(Obj8SeedCases, R3_Rotate10ToMinus20_t0_Is40) { EXPECT_TRUE(Near(value_of("ANIM_rotate 0 1 0 10 -20 5 10 t", 0).x, 40)); }

TEST(Obj8SeedCases, R3_RotateQuarterRange_t0_1) {
  EXPECT_TRUE(Near(value_of("ANIM_rotate 0 1 0 0 -22.5 .25 .5 t", 0).x, 22.5));
  EXPECT_TRUE(Near(value_of("ANIM_rotate 0 1 0 0 -22.5 .25 .5 t", 1).x, -67.5));
}

// R1 R2 R5: no dataref reads 0, equal inputs fold to one key
TEST(Obj8SeedCases, R2_Static90_90_0_0_Is90) {
  EXPECT_TRUE(Near(value_of("ANIM_rotate 0 1 0 90 90 0 0", 123).x, 90));
  Scene s(block("ANIM_rotate 0 1 0 90 90 0 0"));
  EXPECT_TRUE(Near(s.evaluate().rotation_about(0, {0, 1, 0}), 90));
}

// R5: no dataref reads 0, and the rest of the computation still runs
TEST(Obj8SeedCases, R5_TransWithoutDatarefMoves5Forward) {
  Vec3 v = value_of("ANIM_trans 0 1 0 0 1 -10 -1 1", 7);
  EXPECT_TRUE(Near(v.x, 0));
  EXPECT_TRUE(Near(v.y, 1));
  EXPECT_TRUE(Near(v.z, -5));
}

// R3: the numbers rule (1 -> 10 is 9 per 60), not the seed's prose
TEST(Obj8SeedCases, R3_Trans1To10Over60_t120_Is19Up) {
  Vec3 v = value_of("ANIM_trans 0 1 0 0 10 0 0 60 t", 120);
  EXPECT_TRUE(Near(v.x, 0));
  EXPECT_TRUE(Near(v.y, 19));
  EXPECT_TRUE(Near(v.z, 0));
}

TEST(Obj8SeedCases, R3_TwelveKeys_t62_5_IsMinus90) {
  EXPECT_TRUE(Near(value_of(std::string(kTwelveKeys) + "ANIM_rotate_end", 62.5).x, -90));
}

// R4
TEST(Obj8SeedCases, R4_TwelveKeysPlus65LoopedBy65_t70_Is180) {
  std::string body = std::string(kTwelveKeys) + "ANIM_rotate_key 65 0\nANIM_keyframe_loop 65\nANIM_rotate_end";
  EXPECT_TRUE(Near(value_of(body, 70).x, 180));
  // the same loop written after ANIM_rotate_end belongs to the same table
  std::string after = std::string(kTwelveKeys) + "ANIM_rotate_key 65 0\nANIM_rotate_end\nANIM_keyframe_loop 65";
  EXPECT_TRUE(Near(value_of(after, 70).x, 180));
}

// R2
TEST(Obj8SeedCases, R2_KeysOutOfOrderSameAsSorted) {
  std::string shuffled =
      "ANIM_rotate_begin 0 1 0 t\nANIM_rotate_key 30 360\nANIM_rotate_key 5 180\nANIM_rotate_key 60 0\n"
      "ANIM_rotate_key 0 0\nANIM_rotate_key 45 315\nANIM_rotate_key 15 315\nANIM_rotate_key 55 180\n"
      "ANIM_rotate_key 10 270\nANIM_rotate_key 35 360\nANIM_rotate_key 20 337\nANIM_rotate_key 50 270\n"
      "ANIM_rotate_key 40 337\nANIM_rotate_end";
  std::string sorted = std::string(kTwelveKeys) + "ANIM_rotate_end";
  for (double t : {-3.0, 0.0, 2.5, 12.0, 33.0, 47.5, 62.5})
    EXPECT_TRUE(Near(value_of(shuffled, t).x, value_of(sorted, t).x)) << t;
}

// R7
TEST(Obj8SeedCases, R7_SeedShowHideTable) {
  Scene s(block("ANIM_hide 20 70 t\nANIM_show 30 40 t\nANIM_hide 35 45 t\nANIM_show 60 65 t"));
  ASSERT_TRUE(s.ok()) << s.messages();
  const std::pair<double, bool> expect[] = {{10, true},  {20, false}, {30, true},  {35, false}, {40, false},
                                            {60, true},  {65, true},  {66, false}, {70, false}, {71, true}};
  for (auto [t, shown] : expect) EXPECT_EQ(s.evaluate({{"t", t}}).visible(0), shown) << "t = " << t;
}

}  // namespace
}  // namespace pb::obj8::test
