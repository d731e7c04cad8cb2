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
            Lines{"p.yaml:10:13: error: animations.g.obj: missing.obj: cannot open the .obj file: No such file or "
                  "directory (paths are relative to the panel file)"});
}

TEST(AnimationsReader, ObjFileMissingNamesThePathFromThePanelsFolder) {
  Diagnostics d;
  EXPECT_FALSE(load_in_obj_dir("  g: { obj: ../nothere/x.obj }\n", d));
  EXPECT_EQ(test::lines_of(d), Lines{kObjDir + "/p.yaml:10:13: error: animations.g.obj: " + kObjDir +
                                     "/../nothere/x.obj: cannot open the .obj file: No such file or directory (paths "
                                     "are relative to the panel file)"});
}

TEST(AnimationsReader, BlockByDatarefAmbiguousListsTheCandidates) {
  Diagnostics d;
  EXPECT_FALSE(load_in_obj_dir("  g: { obj: needles.obj, block: { dataref: sim/test/speed } }\n", d));
  EXPECT_EQ(test::lines_of(d),
            Lines{kObjDir + "/p.yaml:10:33: error: animations.g.block: dataref 'sim/test/speed' matches 2 blocks; "
                            "select one by line: (of its ANIM_begin):\n"
                            "  line 6: reads sim/test/speed; rotation about [0, 0, 1]: 0 to 270 degrees over keys 0 to 100\n"
                            "  line 13: reads sim/test/speed; rotation about [0, 0, 1]: 0 to 360 degrees over keys 0 to 1000"});
}

TEST(AnimationsReader, BlockNoneMatched) {
  Diagnostics d;
  EXPECT_FALSE(load_in_obj_dir("  g: { obj: needles.obj, block: { line: 7 } }\n", d));
  EXPECT_EQ(test::lines_of(d),
            Lines{kObjDir + "/p.yaml:10:33: error: animations.g.block: no block begins (ANIM_begin) at line 7; "
                            "line 7 is inside the block of line 6: write line: 6"});
}

TEST(AnimationsReader, SeveralBlocksNeedABlockSelector) {
  Diagnostics d;
  EXPECT_FALSE(load_in_obj_dir("  g: { obj: needles.obj }\n", d));
  EXPECT_EQ(test::lines_of(d),
            Lines{kObjDir + "/p.yaml:10:6: error: animations.g: 3 blocks; choose one with block: { name: ... } or "
                            "block: { line: N }:\n"
                            "  line 6: reads sim/test/speed; rotation about [0, 0, 1]: 0 to 270 degrees over keys 0 to 100\n"
                            "  line 13: reads sim/test/speed; rotation about [0, 0, 1]: 0 to 360 degrees over keys 0 to 1000\n"
                            "  line 17: reads sim/test/lamp; shown or hidden"});
}

TEST(AnimationsReader, BlockSelectorNamesExactlyOneField) {
  Diagnostics d;
  EXPECT_FALSE(load_in_obj_dir("  g: { obj: needles.obj, block: { line: 6, tris: 0 } }\n", d));
  EXPECT_EQ(test::lines_of(d),
            Lines{kObjDir + "/p.yaml:10:33: error: animations.g.block: choose the block by exactly one of name: (the "
                            "Blender object's name), line: (of its ANIM_begin), tris: (a TRIS offset it draws) or "
                            "dataref: (one its commands read)"});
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

// The open follow-up of the block selector: a snippet's `line:` counts in the panel file's
// lines, the ones an editor and every message show.
const char* kTwoBlockSnippet =
    "  g:\n"                                      // 10
    "    anim: |\n"                               // 11
    "      ANIM_begin\n"                          // 12
    "        ANIM_rotate 0 0 1 0 90 0 1 sim/a\n"  // 13
    "      ANIM_end\n"                            // 14
    "      ANIM_begin\n"                          // 15
    "        ANIM_hide 0 1 sim/b\n"               // 16
    "      ANIM_end\n";                           // 17

TEST(AnimationsReader, SnippetBlockLinesAreThePanelFilesLines) {
  Diagnostics d;
  const auto cfg = test::loaded(std::string(test::kDevices) + "animations:\n" + kTwoBlockSnippet +
      "    block: { line: 15 }\n", d);
  EXPECT_TRUE(d.empty()) << d.format();
  EXPECT_EQ(cfg.animations[0].block, 1u);
  EXPECT_EQ(cfg.animations[0].model->blocks[1].line, 15);  // the model's lines are the file's
  // Without a selector the list names the file's lines.
  EXPECT_EQ(animations(kTwoBlockSnippet),
            Lines{"p.yaml:11:5: error: animations.g: 2 blocks; choose one with block: { name: ... } or block: { line: "
                  "N }:\n  line 12: reads sim/a; rotation about [0, 0, 1]: 0 to 90 degrees over keys 0 to 1\n"
                  "  line 15: reads sim/b; shown or hidden"});
}

TEST(AnimationsReader, SnippetLineFromTheSnippetsStartStillWorksWithAWarning) {
  // Line 4 of the snippet is file line 15; no block stands at file line 4: the snippet's count
  // is used, and the warning says the line to write. The file's line wins where both could apply.
  Diagnostics d;
  const auto cfg = test::loaded(std::string(test::kDevices) + "animations:\n" + kTwoBlockSnippet +
      "    block: { line: 4 }\n", d);
  EXPECT_EQ(cfg.animations[0].block, 1u);
  EXPECT_EQ(test::lines_of(d), Lines{"p.yaml:18:12: warning: animations.g.block: line 4 counts from the snippet's "
                                     "start, but block lines count in the panel file; write line: 15"});
}

TEST(AnimationsReader, QuotedSnippetLinesCountInTheSnippet) {
  // A quoted snippet stands on one file line: its own lines are the only ones it has.
  Diagnostics d;
  const auto cfg = test::loaded(std::string(test::kDevices) +
      "animations:\n  g: { anim: \"ANIM_begin\\nANIM_end\\nANIM_begin\\nANIM_hide 0 1 "
      "sim/x\\nANIM_end\", block: { line: 3 } }\n", d);
  EXPECT_EQ(cfg.animations[0].block, 1u);
}

TEST(AnimationsReader, BlockByTheExportersName) {
  Diagnostics d;
  auto cfg = load_in_obj_dir("  asi: { obj: xp2b_gauges.obj, block: { name: \"Airspeed Empty\" } }\n"
                             "  needle: { obj: xp2b_gauges.obj, block: { name: \"Airspeed Needle\" } }\n",
                             d);
  ASSERT_TRUE(cfg) << d.format();
  EXPECT_EQ(cfg->animations[0].model->blocks[cfg->animations[0].block].name, "Airspeed Empty");
  EXPECT_EQ(cfg->animations[1].block, cfg->animations[0].block);
}

TEST(AnimationsReader, MisspeltBlockNameIsSuggestedWithTheBlocks) {
  Diagnostics d;
  EXPECT_FALSE(load_in_obj_dir("  clock: { obj: xp2b_gauges.obj, block: { name: \"Clock face\" } }\n", d));
  EXPECT_EQ(test::lines_of(d),
            Lines{kObjDir + "/p.yaml:10:41: error: animations.clock.block: no block or object is named \"Clock face\" "
                            "(did you mean \"Clock Face\"?); its blocks:\n"
                            "  line 25 \"Airspeed Empty\": reads sim/cockpit2/gauges/indicators/airspeed_kts_pilot; "
                            "rotation about [0, 1, 0]: -300 to 0 degrees over keys 0 to 200\n"
                            "  line 41 \"Attitude Empty\": reads sim/cockpit2/gauges/indicators/roll_AHARS_deg_pilot, "
                            "sim/cockpit2/gauges/indicators/pitch_AHARS_deg_pilot; rotation about [0, 0, 1]: -90 to 90 "
                            "degrees over keys -90 to 90; rotation about [1, 0, 0]: -30 to 30 degrees over keys -30 to 30\n"
                            "  line 54 \"Clock Face\": reads sim/time/local_time_sec; nothing moves"});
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
