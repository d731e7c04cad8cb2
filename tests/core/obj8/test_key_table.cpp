// R2 (sort, fold), R3 (interpolate, extrapolate, never clamp), R4 (loop arithmetic).
#include "obj8/key_table.hpp"
#include "obj8_test_util.hpp"

namespace pb::obj8::test {
namespace {

std::vector<Key> keys(std::initializer_list<std::pair<double, double>> kv) {
  std::vector<Key> out;
  for (auto [i, o] : kv) out.push_back({i, {o, 0, 0}});
  return out;
}

TEST(Obj8KeyTable, R2_SortStableLaterWins) {
  auto k = keys({{3, 30}, {1, 10}, {3, 31}, {2, 20}, {1, 11}});
  sort_and_fold(k);
  ASSERT_EQ(k.size(), 3u);
  EXPECT_EQ(k[0].output.x, 11);
  EXPECT_EQ(k[1].output.x, 20);
  EXPECT_EQ(k[2].output.x, 31);
}

TEST(Obj8KeyTable, R3_OneKeyIsConstant) {
  auto k = keys({{5, 30}});
  for (double v : {-1e9, 0.0, 5.0, 1e9}) EXPECT_EQ(interpolate(k, v).x, 30);
}

TEST(Obj8KeyTable, R3_InterpolatesInsideAndExtrapolatesOutside) {
  auto k = keys({{0, 0}, {10, 100}, {20, 50}});
  EXPECT_TRUE(Near(interpolate(k, 5).x, 50));
  EXPECT_TRUE(Near(interpolate(k, 10).x, 100));
  EXPECT_TRUE(Near(interpolate(k, 15).x, 75));
  EXPECT_TRUE(Near(interpolate(k, -10).x, -100));  // along the first segment
  EXPECT_TRUE(Near(interpolate(k, 30).x, 0));      // along the last segment
  EXPECT_TRUE(Near(interpolate(k, 1000).x, -4850));
}

TEST(Obj8KeyTable, R3_EqualOutputsClamp) {
  auto k = keys({{0, 0}, {1, 90}, {2, 90}});
  EXPECT_TRUE(Near(interpolate(k, 5).x, 90));
}

TEST(Obj8KeyTable, R3_TranslationInterpolatesAllThreeAxes) {
  std::vector<Key> k{{0, {0, 0, 0}}, {2, {2, -4, 6}}};
  Vec3 v = interpolate(k, 1);
  EXPECT_TRUE(Near(v.x, 1));
  EXPECT_TRUE(Near(v.y, -2));
  EXPECT_TRUE(Near(v.z, 3));
}

TEST(Obj8KeyTable, R4_LoopWrapsIntoZeroToL) {
  EXPECT_TRUE(Near(apply_loop(70, 65), 5));
  EXPECT_TRUE(Near(apply_loop(-1, 65), 64));
  EXPECT_TRUE(Near(apply_loop(130, 65), 0));
  EXPECT_TRUE(Near(apply_loop(0.25, 1), 0.25));
  EXPECT_EQ(apply_loop(70, 0), 70);  // 0 = no loop
  for (double v : {-1e-18, -1e-300, -3.0, 1e15})
    EXPECT_LT(apply_loop(v, 65), 65) << v;
}

}  // namespace
}  // namespace pb::obj8::test
