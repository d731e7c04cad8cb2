// R8 (frames, post-multiplication in file order), R9 (a block's state), R10 (rotation about
// an axis, translation along an axis), R6 (double precision).
#include <numbers>

#include "obj8_test_util.hpp"

namespace pb::obj8::test {
namespace {

Vec3 origin(const Mat4& m) { return {m[3], m[7], m[11]}; }
Vec3 column(const Mat4& m, int c) { return {m[c], m[4 + c], m[8 + c]}; }

::testing::AssertionResult NearV(Vec3 got, Vec3 want) {
  if (Near(got.x, want.x) && Near(got.y, want.y) && Near(got.z, want.z)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "got (" << got.x << ", " << got.y << ", " << got.z << "), want (" << want.x
                                       << ", " << want.y << ", " << want.z << ")";
}

TEST(Obj8Transforms, R8_PositiveAngleIsCounterClockwiseFromAxisTip) {
  Scene s(block("ANIM_rotate 0 0 1 90 90"));
  Mat4 m = s.evaluate().frame(0);
  EXPECT_TRUE(NearV(column(m, 0), {0, 1, 0}));  // +X turns to +Y about +Z
  EXPECT_TRUE(NearV(column(m, 1), {-1, 0, 0}));
}

TEST(Obj8Transforms, R8_AxesAreNormalised) {
  Scene a(block("ANIM_rotate 0 5 0 0 90 0 1 t"));
  Scene b(block("ANIM_rotate 0 1 0 0 90 0 1 t"));
  Mat4 ma = a.evaluate({{"t", 0.3}}).frame(0), mb = b.evaluate({{"t", 0.3}}).frame(0);
  for (int i = 0; i < 16; ++i) EXPECT_TRUE(Near(ma[i], mb[i])) << i;
}

TEST(Obj8Transforms, R8_TranslateThenRotateSpinsAboutMovedOrigin) {
  Scene s(block("ANIM_trans 5 0 0 5 0 0\nANIM_rotate 0 1 0 90 90"));
  Mat4 m = s.evaluate().frame(0);
  EXPECT_TRUE(NearV(origin(m), {5, 0, 0}));
  EXPECT_TRUE(NearV(column(m, 0), {0, 0, -1}));
}

TEST(Obj8Transforms, R8_RotateThenTranslateSwingsAboutOldOrigin) {
  Scene s(block("ANIM_rotate 0 1 0 90 90\nANIM_trans 5 0 0 5 0 0"));
  Mat4 m = s.evaluate().frame(0);
  EXPECT_TRUE(NearV(origin(m), {0, 0, -5}));  // +X about +Y by 90 lands on -Z
}

TEST(Obj8Transforms, R8_ChildStartsFromParentFrameAtItsBegin) {
  Scene s("ANIM_begin\nANIM_trans 1 0 0 1 0 0\nANIM_begin\nANIM_trans 0 2 0 0 2 0\nANIM_end\nANIM_trans 0 0 3 0 0 3\n"
          "ANIM_begin\nANIM_end\nANIM_end\n");
  auto ev = s.evaluate();
  EXPECT_TRUE(NearV(origin(ev.frame(0)), {1, 0, 3}));
  EXPECT_TRUE(NearV(origin(ev.frame(1)), {1, 2, 0}));  // began before the parent's z move
  EXPECT_TRUE(NearV(origin(ev.frame(2)), {1, 0, 3}));
}

TEST(Obj8Transforms, R9_NestedBlocksDoNotChangeTheParentsState) {
  Scene with("ANIM_begin\nANIM_rotate 0 1 0 0 90 0 1 t\nANIM_begin\nANIM_rotate 1 0 0 45 45\nANIM_trans 9 9 9 9 9 9\nANIM_end\n"
             "ANIM_trans 1 0 0 1 0 0\nANIM_end\n");
  Scene without(block("ANIM_rotate 0 1 0 0 90 0 1 t\nANIM_trans 1 0 0 1 0 0"));
  Mat4 a = with.evaluate({{"t", 0.5}}).frame(0), b = without.evaluate({{"t", 0.5}}).frame(0);
  for (int i = 0; i < 16; ++i) EXPECT_TRUE(Near(a[i], b[i])) << i;
}

TEST(Obj8Transforms, R8_FrameIsTheProductOfRotationMatrices) {
  Scene s(block("ANIM_rotate 1 0 0 30 30\nANIM_rotate 0 1 0 60 60"));
  Mat4 m = s.evaluate().frame(0);
  double c30 = std::cos(std::numbers::pi / 6), s30 = 0.5, c60 = 0.5, s60 = std::sin(std::numbers::pi / 3);
  // Rx(30) * Ry(60), column 0 = Rx * (c60, 0, -s60)
  EXPECT_TRUE(NearV(column(m, 0), {c60, s30 * s60, -c30 * s60}));
}

TEST(Obj8Transforms, R10_AnglesAreNeverWrapped) {
  Scene s(block("ANIM_rotate 0 0 1 0 360 0 1 t"));
  EXPECT_TRUE(Near(s.evaluate({{"t", 2}}).rotation_about(0, {0, 0, 1}), 720));
  EXPECT_TRUE(Near(s.evaluate({{"t", -3.5}}).rotation_about(0, {0, 0, 1}), -1260));
}

TEST(Obj8Transforms, R10_ParallelAddsAntiparallelSubtractsOthersIgnored) {
  Scene s(block("ANIM_rotate 0 0 1 10 10\nANIM_rotate 0 0 -2 3 3\nANIM_rotate 1 0 0 50 50\nANIM_rotate 0 0 3 100 100"));
  auto ev = s.evaluate();
  EXPECT_TRUE(Near(ev.rotation_about(0, {0, 0, 1}), 107));
  EXPECT_TRUE(Near(ev.rotation_about(0, {0, 0, -1}), -107));
  EXPECT_TRUE(Near(ev.rotation_about(0, {1, 0, 0}), 50));
  EXPECT_TRUE(Near(ev.rotation_about(0, {0, 1, 0}), 0));
}

TEST(Obj8Transforms, R10_ChainCountsAncestorsCommandsBeforeTheBlockBegan) {
  Scene s("ANIM_begin\nANIM_rotate 0 0 1 10 10\nANIM_begin\nANIM_rotate 0 0 1 0 360 0 1 t\nANIM_begin\n"
          "ANIM_rotate 0 0 1 1 1\nANIM_end\nANIM_end\nANIM_rotate 0 0 1 1000 1000\nANIM_end\n");
  auto ev = s.evaluate({{"t", 1.5}});
  EXPECT_TRUE(Near(ev.rotation_about(0, {0, 0, 1}), 1010));
  EXPECT_TRUE(Near(ev.rotation_about(1, {0, 0, 1}), 10 + 540));
  EXPECT_TRUE(Near(ev.rotation_about(2, {0, 0, 1}), 10 + 540 + 1));
}

TEST(Obj8Transforms, R10_NearlyParallelExporterAxesCount) {
  Scene s(block("ANIM_rotate_begin -0.00000001 -0.00000001 -1.00000012 t\nANIM_rotate_key 0 0\nANIM_rotate_key 1 90\nANIM_rotate_end"));
  EXPECT_TRUE(Near(s.evaluate({{"t", 1}}).rotation_about(0, {0, 0, 1}), -90));
}

TEST(Obj8Transforms, R10_TranslationAlongIsInTheRootFrame) {
  Scene s("ANIM_begin\nANIM_rotate 0 1 0 90 90\nANIM_begin\nANIM_trans 0 0 0 2 0 0 0 1 t\nANIM_end\nANIM_end\n");
  auto ev = s.evaluate({{"t", 1}});
  EXPECT_TRUE(Near(ev.translation_along(1, {0, 0, 1}), -2));  // +X turned by 90 about +Y is -Z
  EXPECT_TRUE(Near(ev.translation_along(1, {1, 0, 0}), 0));
  EXPECT_TRUE(Near(ev.translation_along(1, {0, 0, -4}), 2));  // axis normalised
}

TEST(Obj8Transforms, DefaultAxisIsTheMovingRotationOnTheChain) {
  // Block 1 moves only by its parent's rotation about X; block 2 has its own moving rotation
  // about -Y (the parent's X rotation is on its chain too: two axes, no default); block 3
  // moves nothing.
  Scene s("ANIM_begin\nANIM_trans 0 0 0 0 0 0\nANIM_rotate 1 0 0 0 90 0 1 a\nANIM_begin\nANIM_trans 1 0 0 1 0 0\n"
          "ANIM_end\nANIM_begin\nANIM_rotate 0 -1 0 0 45 0 1 b\nANIM_rotate 0 0 1 1 1\nANIM_end\nANIM_end\n"
          "ANIM_begin\nANIM_rotate 0 0 1 30 30\nANIM_end\n");
  auto ev = s.evaluate();
  ASSERT_TRUE(ev.default_axis(1).has_value());
  EXPECT_TRUE(NearV(*ev.default_axis(1), {1, 0, 0}));
  EXPECT_FALSE(ev.default_axis(2).has_value());  // X and -Y both move on its chain
  EXPECT_FALSE(ev.default_axis(3).has_value());  // a constant rotation belongs to the frame
}

TEST(Obj8Transforms, R6_DoublePrecision) {
  // float would lose the 1e-9 step at 1e3
  Scene s(block("ANIM_trans 0 0 0 1 0 0 0 1 t"));
  EXPECT_EQ(s.evaluate({{"t", 1000.000000001}}).command_value(0).x, 1000.000000001);
}

}  // namespace
}  // namespace pb::obj8::test
