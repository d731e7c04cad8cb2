// What moves in a block (obj8/motion.hpp): the moving rotation an output's NAME.rotation
// means, the moving translation of NAME.translation, and the datarefs each value depends on.
#include "obj8/motion.hpp"

#include "obj8_test_util.hpp"

namespace pb::obj8::test {
namespace {

// XPlane2Blender writes one key table per axis; the first is often constant (the gauge face's
// 74.3 degree tilt about X at every key) and the second moves the needle (about Y).
const char* kExporterNeedle =
    "A\n800\nOBJ\n\n"
    "# 1 Empty: Airspeed Empty\n"
    "ANIM_begin\n"
    "\tANIM_trans 0.1 0.2 0.3 0.1 0.2 0.3 0 0 none\n"
    "\tANIM_rotate_begin 1.0 0.0 0.0 sim/cockpit2/gauges/indicators/airspeed_kts_pilot\n"
    "\t\tANIM_rotate_key 0.0 74.3\n"
    "\t\tANIM_rotate_key 200.0 74.3\n"
    "\tANIM_rotate_end\n"
    "\tANIM_rotate_begin 0.0 1.0 0.0 sim/cockpit2/gauges/indicators/airspeed_kts_pilot\n"
    "\t\tANIM_rotate_key 0.0 0.0\n"
    "\t\tANIM_rotate_key 40.0 -20.0\n"
    "\t\tANIM_rotate_key 200.0 -300.0\n"
    "\tANIM_rotate_end\n"
    "\tANIM_hide 0 0.5 sim/cockpit/electrical/avionics_on\n"
    "ANIM_end\n";

TEST(Obj8Motion, AConstantKeyTableDoesNotMoveAndTheMovingOneIsTheAxis) {
  Scene s(kExporterNeedle);
  ASSERT_TRUE(s.ok()) << s.messages();
  auto g = moving_rotations(*s.model, 0);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_DOUBLE_EQ(g[0].axis.y, 1.0);
  EXPECT_DOUBLE_EQ(g[0].lo, -300.0);
  EXPECT_DOUBLE_EQ(g[0].hi, 0.0);
  EXPECT_EQ(g[0].lines, std::vector<int>{12});  // its ANIM_rotate_begin
  auto axis = moving_rotation_axis(*s.model, 0);
  ASSERT_TRUE(axis);
  EXPECT_DOUBLE_EQ(axis->y, 1.0);
  EXPECT_TRUE(s.evaluate().default_axis(0).has_value());
}

TEST(Obj8Motion, TheNeedleDependsOnWhatTurnsItNotOnWhatHidesIt) {
  Scene s(kExporterNeedle);
  ASSERT_TRUE(s.ok()) << s.messages();
  const auto asi = *s.names.find("sim/cockpit2/gauges/indicators/airspeed_kts_pilot");
  const auto avionics = *s.names.find("sim/cockpit/electrical/avionics_on");
  EXPECT_EQ(rotation_datarefs(*s.model, 0, {0, 1, 0}), std::vector<DatarefId>{asi});
  EXPECT_EQ(rotation_datarefs(*s.model, 0, {0, 0, 1}), std::vector<DatarefId>{});
  EXPECT_EQ(visibility_datarefs(*s.model, 0), std::vector<DatarefId>{avionics});
  EXPECT_EQ(frame_datarefs(*s.model, 0), std::vector<DatarefId>{asi});  // the constant tilt reads it but never moves
}

TEST(Obj8Motion, R10_ParallelAndAntiparallelRotationsAreOneGroup) {
  Scene s(block("ANIM_rotate 0 0 1 0 90 0 1 a\nANIM_rotate 0 0 -1 0 30 0 1 b\nANIM_rotate 1 0 0 10 10 0 1 c"));
  auto g = moving_rotations(*s.model, 0);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_DOUBLE_EQ(g[0].lo, -30);  // 0..90 plus -(0..30)
  EXPECT_DOUBLE_EQ(g[0].hi, 90);
  EXPECT_EQ(g[0].lines.size(), 2u);
}

TEST(Obj8Motion, TwoMovingAxesHaveNoDefault) {
  Scene s(block("ANIM_rotate 1 0 0 0 10 0 1 a\nANIM_rotate 0 1 0 0 90 0 1 b"));
  EXPECT_EQ(moving_rotations(*s.model, 0).size(), 2u);
  EXPECT_FALSE(moving_rotation_axis(*s.model, 0));
}

TEST(Obj8Motion, AStaticRotationOrOneWithoutADatarefIsConstant) {
  Scene s(block("ANIM_rotate 0 1 0 10 30\nANIM_rotate 0 0 1 0 45 0 1 none"));
  EXPECT_TRUE(moving_rotations(*s.model, 0).empty());
}

TEST(Obj8Motion, TheMovingTranslationAndItsDirection) {
  Scene s(block("ANIM_trans 0 0 0 0 0 0 0 0 none\nANIM_trans 0 0.01 0 0 0.05 0 0 1 lever"));
  auto g = moving_translations(*s.model, 0);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_DOUBLE_EQ(g[0].axis.y, 1.0);
  EXPECT_DOUBLE_EQ(g[0].lo, 0.01);
  EXPECT_DOUBLE_EQ(g[0].hi, 0.05);
  EXPECT_TRUE(g[0].straight);
  ASSERT_TRUE(moving_translation_axis(*s.model, 0));
}

TEST(Obj8Motion, AKeyTableThatBendsIsNotOneAxis) {
  Scene s(block("ANIM_trans_begin t\nANIM_trans_key 0 0 0 0\nANIM_trans_key 1 1 0 0\nANIM_trans_key 2 1 1 0\n"
                "ANIM_trans_end"));
  auto g = moving_translations(*s.model, 0);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_FALSE(g[0].straight);
  EXPECT_FALSE(moving_translation_axis(*s.model, 0));
}

TEST(Obj8Motion, AChildInheritsItsParentsMovingRotationBeforeItBegan) {
  Scene s("ANIM_begin\nANIM_rotate 0 1 0 0 360 0 10 a\nANIM_begin\nANIM_end\nANIM_rotate 1 0 0 0 90 0 1 b\n"
          "ANIM_end\n");
  auto g = moving_rotations(*s.model, 1);
  ASSERT_EQ(g.size(), 1u);  // the parent's X rotation came after the child began: not on its chain
  EXPECT_DOUBLE_EQ(g[0].axis.y, 1.0);
}

TEST(Obj8Motion, AxisTextIsWhatAUserWrites) {
  EXPECT_EQ(axis_text({0, 1, 0}), "[0, 1, 0]");
  EXPECT_EQ(axis_text({0.70710678, -0.70710678, 0}), "[0.7071, -0.7071, 0]");
  EXPECT_EQ(axis_text({-0.00000001, 0, -1}), "[0, 0, -1]");
}

}  // namespace
}  // namespace pb::obj8::test
