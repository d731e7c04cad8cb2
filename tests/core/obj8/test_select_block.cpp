// select_block: an output binds to a block by ANIM_begin line, TRIS offset, or dataref.
#include <algorithm>
#include <fstream>
#include <iterator>

#include "obj8_test_util.hpp"
#include "support/skip_or_fail.hpp"

namespace pb::obj8::test {
namespace {

const char* kFile =
    "ANIM_begin\n"                         // 1
    "  ANIM_rotate 0 0 1 0 90 0 1 a\n"     // 2
    "  TRIS 0 6\n"                         // 3
    "  ANIM_begin\n"                       // 4
    "    ANIM_trans 0 0 0 1 0 0 0 1 b\n"   // 5
    "    TRIS 6 6\n"                       // 6
    "  ANIM_end\n"                         // 7
    "ANIM_end\n"                           // 8
    "ANIM_begin\n"                         // 9
    "  ANIM_show 0 1 b\n"                  // 10
    "  TRIS 12 6\n"                        // 11
    "ANIM_end\n";

class Obj8SelectBlock : public ::testing::Test {
 protected:
  Scene s{kFile};
  std::variant<BlockIndex, std::string> pick(BlockSelector sel) { return select_block(*s.model, s.names, sel); }
};

TEST_F(Obj8SelectBlock, ByLine) {
  EXPECT_EQ(std::get<BlockIndex>(pick({.line = 4})), 1u);
  EXPECT_EQ(std::get<BlockIndex>(pick({.line = 9})), 2u);
  // A line inside a block names the block it is in.
  EXPECT_EQ(std::get<std::string>(pick({.line = 5})),
            "no block begins (ANIM_begin) at line 5; line 5 is inside the block of line 4: write line: 4");
  EXPECT_EQ(std::get<std::string>(pick({.line = 3})),
            "no block begins (ANIM_begin) at line 3; line 3 is inside the block of line 1: write line: 1");
  // Outside every block: the file's blocks, one per line.
  EXPECT_EQ(std::get<std::string>(pick({.line = 20})),
            "no block begins (ANIM_begin) at line 20; its blocks:\n"
            "  line 1: reads a; rotation about [0, 0, 1]: 0 to 90 degrees over keys 0 to 1\n"
            "  line 4: reads b; rotation about [0, 0, 1]: 0 to 90 degrees over keys 0 to 1; translation along [1, 0, 0]: "
            "0 to 1 metres over keys 0 to 1\n"
            "  line 9: reads b; shown or hidden");
}

TEST_F(Obj8SelectBlock, ByTrisOffset) {
  EXPECT_EQ(std::get<BlockIndex>(pick({.tris_offset = 0})), 0u);
  EXPECT_EQ(std::get<BlockIndex>(pick({.tris_offset = 6})), 1u);  // the nested block, not its parent
  EXPECT_EQ(std::get<BlockIndex>(pick({.tris_offset = 12})), 2u);
  EXPECT_NE(std::get<std::string>(pick({.tris_offset = 3})).find("no block draws TRIS at offset 3"), std::string::npos);
}

TEST_F(Obj8SelectBlock, ByDatarefOwnCommandsOnly) {
  EXPECT_EQ(std::get<BlockIndex>(pick({.dataref = "a"})), 0u);
  EXPECT_EQ(std::get<std::string>(pick({.dataref = "b"})),
            "dataref 'b' matches 2 blocks; select one by line: (of its ANIM_begin):\n"
            "  line 4: reads b; rotation about [0, 0, 1]: 0 to 90 degrees over keys 0 to 1; translation along [1, 0, 0]: "
            "0 to 1 metres over keys 0 to 1\n"
            "  line 9: reads b; shown or hidden");
  EXPECT_NE(std::get<std::string>(pick({.dataref = "zzz"})).find("no block's own commands read dataref 'zzz'"),
            std::string::npos);
}

TEST_F(Obj8SelectBlock, ExactlyOneField) {
  EXPECT_TRUE(std::holds_alternative<std::string>(pick({})));
  EXPECT_TRUE(std::holds_alternative<std::string>(pick({.line = 1, .tris_offset = 0})));
}

TEST(Obj8SelectBlockEmpty, EmptyFileSaysSo) {
  Scene s("VT 1 2 3\n");
  auto r = select_block(*s.model, s.names, {.line = 1});
  EXPECT_NE(std::get<std::string>(r).find("the file has no ANIM_begin blocks"), std::string::npos);
}

// XPlane2Blender writes each Blender object's name in a comment before its commands: the
// block's name before ANIM_begin, an object drawn in a block before its TRIS.
const char* kNamed =
    "# 0 ROOT\n"                                                          // 1
    "# 1 Empty: Airspeed Empty\n"                                         // 2
    "ANIM_begin\n"                                                        // 3
    "\tANIM_rotate_begin 0 1 0 sim/cockpit2/gauges/indicators/airspeed_kts_pilot\n"  // 4
    "\tANIM_rotate_key 0 0\n"                                             // 5
    "\tANIM_rotate_key 200 -300\n"                                        // 6
    "\tANIM_rotate_end\n"                                                 // 7
    "\t# 2 Object: Airspeed Needle\n"                                     // 8
    "\tTRIS 0 6\n"                                                        // 9
    "ANIM_end\n"                                                          // 10
    "# ARMATURE: Clock Armature\tweight: 0\n"                             // 11 (the older form)
    "ANIM_begin\n"                                                        // 12
    "  # MATERIAL: Material\n"                                            // 13 (not an object)
    "  ANIM_show 0 1 sim/time/local_time_sec\n"                           // 14
    "  TRIS 6 6\n"                                                        // 15
    "ANIM_end\n"                                                          // 16
    "# airspeed: a comment that is no name\n"                             // 17
    "ANIM_begin\n"                                                        // 18
    "  ANIM_hide 0 1 sim/x\n"                                             // 19
    "ANIM_end\n";                                                         // 20

TEST(Obj8BlockNames, ReadFromTheExportersComments) {
  Scene s(kNamed);
  ASSERT_TRUE(s.ok()) << s.messages();
  ASSERT_EQ(s.model->blocks.size(), 3u);
  EXPECT_EQ(s.model->blocks[0].name, "Airspeed Empty");
  EXPECT_EQ(s.model->blocks[0].objects, std::vector<std::string>{"Airspeed Needle"});
  EXPECT_EQ(s.model->blocks[0].end_line, 10);
  EXPECT_EQ(s.model->blocks[1].name, "Clock Armature");
  EXPECT_TRUE(s.model->blocks[1].objects.empty());
  EXPECT_EQ(s.model->blocks[2].name, "");
}

TEST(Obj8BlockNames, SelectByBlockOrObjectName) {
  Scene s(kNamed);
  auto pick = [&](BlockSelector sel) { return select_block(*s.model, s.names, sel); };
  EXPECT_EQ(std::get<BlockIndex>(pick({.name = "Airspeed Empty"})), 0u);
  EXPECT_EQ(std::get<BlockIndex>(pick({.name = "Airspeed Needle"})), 0u);  // the block that draws it
  EXPECT_EQ(std::get<BlockIndex>(pick({.name = "Clock Armature"})), 1u);
  EXPECT_EQ(std::get<std::string>(pick({.name = "Airspeed Neddle"})),
            "no block or object is named \"Airspeed Neddle\" (did you mean \"Airspeed Needle\"?); its blocks:\n"
            "  line 3 \"Airspeed Empty\": reads sim/cockpit2/gauges/indicators/airspeed_kts_pilot; rotation about "
            "[0, 1, 0]: -300 to 0 degrees over keys 0 to 200\n"
            "  line 12 \"Clock Armature\": reads sim/time/local_time_sec; shown or hidden\n"
            "  line 18: reads sim/x; shown or hidden");
  // A line inside a named block says its name too.
  EXPECT_EQ(std::get<std::string>(pick({.line = 6})),
            "no block begins (ANIM_begin) at line 6; line 6 is inside the block \"Airspeed Empty\" of line 3: write "
            "line: 3 (or name: \"Airspeed Empty\")");
  // A misspelt dataref gets a suggestion from the ones the file reads.
  EXPECT_EQ(std::get<std::string>(pick({.dataref = "sim/time/local_time_secs"})).substr(0, 110),
            "no block's own commands read dataref 'sim/time/local_time_secs' (did you mean 'sim/time/local_time_sec'?); "
            "its");
}

TEST(Obj8BlockNames, TwoBlocksOfOneNameAreListed) {
  Scene s("# 1 Empty: Needle\nANIM_begin\nANIM_hide 0 1 a\nANIM_end\n# 1 Empty: Needle\nANIM_begin\nANIM_hide 0 1 "
          "b\nANIM_end\n");
  EXPECT_EQ(std::get<std::string>(select_block(*s.model, s.names, {.name = "Needle"})),
            "name \"Needle\" matches 2 blocks; select one by line: (of its ANIM_begin):\n"
            "  line 2 \"Needle\": reads a; shown or hidden\n"
            "  line 6 \"Needle\": reads b; shown or hidden");
}

TEST(Obj8BlockList, FoldedAfterTwentyWithHowManyMore) {
  std::string text;
  for (int i = 0; i < 23; ++i) text += "ANIM_begin\nANIM_hide 0 1 sim/d" + std::to_string(i) + "\nANIM_end\n";
  Scene s(text);
  std::vector<BlockIndex> all;
  for (BlockIndex b = 0; b < 23; ++b) all.push_back(b);
  const auto list = block_list(*s.model, s.names, all);
  EXPECT_EQ(std::count(list.begin(), list.end(), '\n'), 21);
  EXPECT_NE(list.find("\n  line 58: reads sim/d19; shown or hidden\n  and 3 more"), std::string::npos) << list;
  EXPECT_EQ(list.substr(list.size() - 13), "\n  and 3 more");
}

TEST(Obj8BlockList, ManyDatarefsAreCounted) {
  Scene s("ANIM_begin\nANIM_show 0 1 a\nANIM_show 0 1 b\nANIM_show 0 1 c\nANIM_show 0 1 d\nANIM_show 0 1 e\nANIM_end\n");
  EXPECT_EQ(describe_block(*s.model, s.names, 0), "line 1: reads a, b, c and 2 more; shown or hidden");
  Scene still("ANIM_begin\nANIM_rotate 1 0 0 74.3 74.3\nANIM_end\n");
  EXPECT_EQ(describe_block(*still.model, still.names, 0), "line 1: reads no dataref; nothing moves");
}

// A real XPlane2Blender export (shared/corpus, read in place): armature bones name the blocks,
// the meshes they carry name the objects.
TEST(Obj8BlockNames, RealXPlane2BlenderExport) {
  const std::string path = std::string(PB_SHARED_DIR) +
                           "/corpus/obj8/xplane2blender/tests/animation/fixtures/nested_bones/"
                           "test_4_Armature_multiple_arms_child_bones_on_each.obj";
  std::ifstream in(path, std::ios::binary);
  if (!in) PB_SKIP_LOUDLY("no corpus file " << path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Scene s(text);
  ASSERT_TRUE(s.ok()) << s.messages();
  auto pick = [&](BlockSelector sel) { return select_block(*s.model, s.names, sel); };
  const auto root = std::get<BlockIndex>(pick({.name = "Bone_root"}));
  EXPECT_EQ(s.model->blocks[root].line, 208);
  const auto a1 = std::get<BlockIndex>(pick({.name = "Bone_sys_a_1"}));
  EXPECT_EQ(s.model->blocks[a1].line, 222);
  EXPECT_EQ(std::get<BlockIndex>(pick({.name = "4_Cube_a_1_2"})), a1);  // the mesh that bone carries
  EXPECT_EQ(std::get<BlockIndex>(pick({.name = "4_Cube_root"})), root);
}

}  // namespace
}  // namespace pb::obj8::test
