// append_model: one evaluator over several animations gives each what its own would (R7, R8).
#include "obj8_test_util.hpp"

namespace pb::obj8::test {
namespace {

const char* kA =
    "ANIM_begin\nANIM_trans 0 0 0 1 0 0 0 1 a\nANIM_hide 0.5 1 a\n"
    "ANIM_begin\nANIM_rotate 0 1 0 0 90 0 1 a\nANIM_end\nANIM_end\n";
const char* kB = "ANIM_begin\nANIM_rotate_begin 0 0 1 b\nANIM_rotate_key 0 0\nANIM_rotate_key 2 360\nANIM_rotate_end\nANIM_end\n";

TEST(Obj8AppendModel, CombinedEvaluationEqualsEachPartAlone) {
  DatarefTable names;
  Diagnostics diags;
  auto a = parse(kA, {"a.obj"}, names, diags);
  auto b = parse(kB, {"b.obj"}, names, diags);
  ASSERT_TRUE(a && b) << diags.format();
  AnimModel all;
  EXPECT_EQ(append_model(all, *a), 0u);
  const BlockIndex base_b = append_model(all, *b);
  ASSERT_EQ(base_b, 2u);
  ASSERT_EQ(all.blocks.size(), 3u);
  EXPECT_EQ(all.blocks[1].parent, 0u);
  EXPECT_EQ(all.blocks[2].parent, kNoBlock);  // B's top block stays top-level
  EXPECT_EQ(all.blocks[2].commands.front(), a->commands.size());

  std::vector<double> v(names.size(), 0.0);
  v[*names.find("a")] = 0.75;  // hides A, turns its child 67.5 degrees
  v[*names.find("b")] = 1.5;   // 270 degrees
  Evaluator ea(*a), eb(*b), ec(all);
  ea.evaluate_all(v);
  eb.evaluate_all(v);
  ec.evaluate_all(v);
  const Vec3 y{0, 1, 0}, z{0, 0, 1}, x{1, 0, 0};
  EXPECT_EQ(ec.visible(0), ea.visible(0));
  EXPECT_FALSE(ec.visible(1));                // R7: the child starts hidden with its parent
  EXPECT_TRUE(ec.visible(base_b));            // B is not hidden by A's hide (R7: restored at ANIM_end)
  EXPECT_TRUE(Near(ec.rotation_about(1, y), ea.rotation_about(1, y)));
  EXPECT_TRUE(Near(ec.translation_along(1, x), 0.75));
  EXPECT_TRUE(Near(ec.rotation_about(base_b, z), eb.rotation_about(0, z)));
  EXPECT_TRUE(Near(ec.rotation_about(base_b, z), 270));

  // Incremental: a change of b wakes only B's block.
  v[*names.find("b")] = 0.5;
  const DatarefId changed[] = {*names.find("b")};
  auto woken = ec.evaluate_changed(changed, v);
  ASSERT_EQ(woken.size(), 1u);
  EXPECT_EQ(woken[0], base_b);
  EXPECT_TRUE(Near(ec.rotation_about(base_b, z), 90));
}

}  // namespace
}  // namespace pb::obj8::test
