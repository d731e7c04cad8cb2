// The animations: section: anim: snippets (their OBJ8 errors placed in the YAML file), obj:
// files (errors in the .obj file), and the choice of one block.
#include <gtest/gtest.h>

#include "panel_text.hpp"

namespace pb::config {
namespace {

using test::Lines;

Lines animations(const std::string& lines) {
  return test::load_lines(std::string(test::kDevices) + "animations:\n" + lines);
}

// A panel file that stands in the fixtures' obj/ folder, so that `obj:` paths resolve there.
const std::string kObjDir = std::string(PB_SOURCE_DIR) + "/tests/config/fixtures/obj";
std::optional<PanelConfig> load_in_obj_dir(const std::string& lines, Diagnostics& d) {
  return load_panel_text(std::string(test::kDevices) + "animations:\n" + lines, kObjDir + "/p.yaml", d);
}

TEST(AnimationsReader, BothAnimAndObj) {
  EXPECT_EQ(animations("  g: { anim: \"ANIM_begin\\nANIM_end\", obj: x.obj }\n"),
            Lines{"p.yaml:10:6: error: animations.g: give either anim: (an OBJ8 snippet) or obj: (an .obj file), "
                  "not both"});
}

TEST(AnimationsReader, NeitherAnimNorObj) {
  EXPECT_EQ(animations("  g: { block: { line: 1 } }\n"),
            Lines{"p.yaml:10:6: error: animations.g: give anim: (an OBJ8 snippet) or obj: (an .obj file)"});
}

TEST(AnimationsReader, Obj8ErrorInBlockScalarAtItsLineInTheYamlFile) {
  EXPECT_EQ(animations("  g:\n"
                       "    anim: |\n"
                       "      ANIM_begin\n"
                       "        ANIM_rotate_begin 0 0 -1 sim/x\n"
                       "          ANIM_rotate_key 0 zero\n"
                       "        ANIM_rotate_end\n"
                       "      ANIM_end\n"),
            Lines{"p.yaml:14:29: error: animations.g: expected a number for angle (ANIM_rotate_key value angle), got "
                  "'zero'"});
}

TEST(AnimationsReader, Obj8ErrorInQuotedSnippetAtTheScalarsLine) {
  // A quoted scalar is one YAML line whatever its \n escapes: every snippet line maps to the
  // first character inside the quotes (column 15; the quote is column 14).
  EXPECT_EQ(animations("  g: { anim: \"ANIM_begin\\nANIM_rotate_key 0 0\\nANIM_end\" }\n"),
            Lines{"p.yaml:10:15: error: animations.g: ANIM_rotate_key outside ANIM_rotate_begin/ANIM_rotate_end"});
}

TEST(AnimationsReader, Obj8ErrorInObjFileAtItsLineInThatFile) {
  Diagnostics d;
  EXPECT_FALSE(load_in_obj_dir("  g: { obj: broken.obj }\n", d));
  EXPECT_EQ(test::lines_of(d),
            Lines{kObjDir + "/broken.obj:6:28: error: expected a number for v2 (ANIM_rotate x y z r1 r2 (static, 5 "
                            "numbers) or ANIM_rotate x y z r1 r2 v1 v2 [dataref]), got 'one'"});
}

TEST(AnimationsReader, ObjFileMissing) {
  EXPECT_EQ(animations("  g: { obj: missing.obj }\n"),
            Lines{"p.yaml:10:13: error: animations.g.obj: cannot read 'missing.obj' (paths are relative to the panel "
                  "file)"});
}

TEST(AnimationsReader, ObjFileMissingNamesThePathFromThePanelsFolder) {
  Diagnostics d;
  EXPECT_FALSE(load_in_obj_dir("  g: { obj: ../nothere/x.obj }\n", d));
  EXPECT_EQ(test::lines_of(d), Lines{kObjDir + "/p.yaml:10:13: error: animations.g.obj: cannot read '" + kObjDir +
                                     "/../nothere/x.obj' (paths are relative to the panel file)"});
}

TEST(AnimationsReader, BlockByDatarefAmbiguousListsTheCandidates) {
  Diagnostics d;
  EXPECT_FALSE(load_in_obj_dir("  g: { obj: needles.obj, block: { dataref: sim/test/speed } }\n", d));
  EXPECT_EQ(test::lines_of(d),
            Lines{kObjDir + "/p.yaml:10:33: error: animations.g.block: dataref 'sim/test/speed' matches 2 blocks: "
                            "block 0 (ANIM_begin at line 6), block 1 (ANIM_begin at line 13); select by line of "
                            "ANIM_begin instead"});
}

TEST(AnimationsReader, BlockNoneMatched) {
  Diagnostics d;
  EXPECT_FALSE(load_in_obj_dir("  g: { obj: needles.obj, block: { line: 7 } }\n", d));
  EXPECT_EQ(test::lines_of(d),
            Lines{kObjDir + "/p.yaml:10:33: error: animations.g.block: no block begins (ANIM_begin) at line 7; "
                            "blocks: block 0 (ANIM_begin at line 6), block 1 (ANIM_begin at line 13), block 2 "
                            "(ANIM_begin at line 17)"});
}

TEST(AnimationsReader, SeveralBlocksNeedABlockSelector) {
  Diagnostics d;
  EXPECT_FALSE(load_in_obj_dir("  g: { obj: needles.obj }\n", d));
  EXPECT_EQ(test::lines_of(d), Lines{kObjDir + "/p.yaml:10:6: error: animations.g: 3 blocks; choose one with block: "
                                               "{ line: N } (blocks at line 6, line 13, line 17)"});
}

TEST(AnimationsReader, BlockSelectorNamesExactlyOneField) {
  Diagnostics d;
  EXPECT_FALSE(load_in_obj_dir("  g: { obj: needles.obj, block: { line: 6, tris: 0 } }\n", d));
  EXPECT_EQ(test::lines_of(d),
            Lines{kObjDir + "/p.yaml:10:33: error: animations.g.block: choose the block by exactly one of line: (its "
                            "ANIM_begin), tris: (a TRIS offset it draws) or dataref: (one its commands read)"});
}

TEST(AnimationsReader, BlockByLineTrisAndDataref) {
  Diagnostics d;
  auto cfg = load_in_obj_dir("  a: { obj: needles.obj, block: { line: 13 } }\n"
                             "  b: { obj: needles.obj, block: { tris: 12 } }\n"
                             "  c: { obj: needles.obj, block: { dataref: sim/test/lamp } }\n",
                             d);
  ASSERT_TRUE(cfg) << d.format();
  ASSERT_EQ(cfg->animations.size(), 3u);
  EXPECT_EQ(cfg->animations[0].block, 1u);
  EXPECT_EQ(cfg->animations[1].block, 2u);
  EXPECT_EQ(cfg->animations[2].block, 2u);
  EXPECT_EQ(cfg->animations[0].source_file, kObjDir + "/needles.obj");
}

TEST(AnimationsReader, MisspeltBlockIsSuggested) {
  EXPECT_EQ(animations("  g: { anim: \"ANIM_begin\\nANIM_hide 0 1 sim/x\\nANIM_end\", blok: { line: 1 } }\n"),
            Lines{"p.yaml:10:59: error: animations.g: unknown key 'blok' (did you mean 'block'?); valid keys: anim or "
                  "block"});
}

TEST(AnimationsReader, SnippetWithoutBlocks) {
  EXPECT_EQ(animations("  g: { anim: \"TRIS 0 3\" }\n"),
            Lines{"p.yaml:10:6: error: animations.g: has no ANIM_begin block to drive an output"});
}

TEST(AnimationsReader, NameWithADot) {
  EXPECT_EQ(animations("  a.b: { anim: \"ANIM_begin\\nANIM_end\" }\n"),
            Lines{"p.yaml:10:3: error: animations: a name has no '.', '/' or spaces (outputs write NAME.rotation), got "
                  "'a.b'"});
}

TEST(AnimationsReader, DuplicateName) {
  EXPECT_EQ(animations("  g: { anim: \"ANIM_begin\\nANIM_end\" }\n  g: { anim: \"ANIM_begin\\nANIM_end\" }\n"),
            Lines{"p.yaml:11:3: error: animations: duplicate key 'g' (first at line 10); a key appears once in a "
                  "mapping"});
}

}  // namespace
}  // namespace pb::config
