// The reader's model: R0 (file or snippet), R0a (skipping, TRIS), R1/R2 (tables), R4 (loops
// attach), R5 (datarefs), blocks and parent links.
#include "obj8_test_util.hpp"

namespace pb::obj8::test {
namespace {

std::size_t warnings(const Scene& s) {
  std::size_t n = 0;
  for (const auto& d : s.diags.items()) n += d.severity == Severity::warning;
  return n;
}

TEST(Obj8Parser, R0_WholeFileWithHeaderBlankLinesAndCrlf) {
  Scene s("\xEF\xBB\xBF" "A\r\n\r\n800 written by hand\r\nOBJ\r\n\r\nPOINT_COUNTS 0 0 0 0\r\nANIM_begin\r\nANIM_rotate 0 0 1 5 5\r\nANIM_end\r\n");
  ASSERT_TRUE(s.ok()) << s.messages();
  ASSERT_EQ(s.model->blocks.size(), 1u);
  EXPECT_EQ(s.model->blocks[0].line, 7);
  EXPECT_TRUE(s.diags.empty()) << s.messages();
}

TEST(Obj8Parser, R0_BareSnippet) {
  Scene s(block("ANIM_rotate 0 1 0 0 90 0 1 sim/x"));
  ASSERT_TRUE(s.ok()) << s.messages();
  EXPECT_EQ(s.model->commands.size(), 1u);
}

TEST(Obj8Parser, R0_BadHeaderIsAnError) {
  EXPECT_NE(first_error("I\n700\nOBJ\n").find("test.obj:2:1: error: expected 800"), std::string::npos)
      << first_error("I\n700\nOBJ\n");
  EXPECT_NE(first_error("I\n800\nOBJECT\n").find("test.obj:3:1: error: expected OBJ"), std::string::npos);
}

TEST(Obj8Parser, R0a_NonAnimationCommandsAreSkippedSilently) {
  Scene s("I\n800\nOBJ\nTEXTURE a.png\nPOINT_COUNTS 3 0 0 3\nVT 0 0 0 0 1 0 0 0\nIDX10 0 1 2 3 4 5 6 7 8 9\nIDX 0\n"
          "ATTR_manip_push hand 1 2 # free text tooltip ANIM_begin\nLIGHT_NAMED x 0 0 0\nGLOBAL_specular 1\n"
          "IF foo\nENDIF\nEMITTER e 0 0 0 0 0 0\nLINES 0 2\nLIGHTS 0 1\n" + block("TRIS 0 3"));
  ASSERT_TRUE(s.ok()) << s.messages();
  EXPECT_TRUE(s.diags.empty()) << s.messages();
  EXPECT_EQ(s.model->blocks.size(), 1u);
}

TEST(Obj8Parser, R0a_UnknownCommandWarnsOncePerName) {
  Scene s("FOO 1\nFOO 2\nBAR\nANIM_future 1 2\n" + block("FOO 3"));
  ASSERT_TRUE(s.ok()) << s.messages();
  ASSERT_EQ(warnings(s), 3u) << s.messages();
  EXPECT_EQ(s.diags.items()[0].format(), "test.obj:1:1: warning: unknown command 'FOO' skipped (not an OBJ8 command this reader knows)");
  EXPECT_NE(s.diags.items()[2].message.find("ANIM_future"), std::string::npos);
}

TEST(Obj8Parser, R0a_UnknownNameWarningsAreCapped) {
  std::string text;
  for (int i = 0; i < 1000; ++i) text += "JUNK" + std::to_string(i) + "\n";
  Scene s(text);
  ASSERT_TRUE(s.ok());
  EXPECT_LE(warnings(s), 40u);
  EXPECT_NE(s.messages().find("more unknown commands follow"), std::string::npos);
}

TEST(Obj8Parser, R0a_TrisRangesAreRememberedWithTheirBlock) {
  Scene s("TRIS 0 6\nANIM_begin\nTRIS 6 12\nANIM_begin\nTRIS 18 3\nANIM_end\nTRIS 21 3\nANIM_end\n");
  ASSERT_TRUE(s.ok()) << s.messages();
  ASSERT_EQ(s.model->blocks.size(), 2u);
  const auto& t0 = s.model->blocks[0].tris;
  ASSERT_EQ(t0.size(), 2u);
  EXPECT_EQ(t0[0].offset, 6);
  EXPECT_EQ(t0[0].count, 12);
  EXPECT_EQ(t0[0].line, 3);
  EXPECT_EQ(t0[1].offset, 21);
  ASSERT_EQ(s.model->blocks[1].tris.size(), 1u);
  EXPECT_EQ(s.model->blocks[1].tris[0].offset, 18);
}

TEST(Obj8Parser, R0b_TokensAfterACompleteCommandAreIgnored) {
  Scene s(block("ANIM_rotate 0 1 0 0 90 0 1 t extra 7 tokens\nANIM_show 0 1 t more"));
  ASSERT_TRUE(s.ok()) << s.messages();
  EXPECT_EQ(s.model->commands.size(), 2u);
}

TEST(Obj8Parser, R1_EveryRotationAndTranslationIsAKeyTable) {
  Scene s(block("ANIM_rotate 0 2 0 10 20 1 3 t\nANIM_trans 1 2 3 4 5 6 -1 1 u\nANIM_rotate 1 0 0 7 8\nANIM_trans 1 1 1 2 2 2"));
  ASSERT_TRUE(s.ok()) << s.messages();
  const auto& c = s.model->commands;
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].kind, CommandKind::rotate);
  EXPECT_EQ(c[0].axis.y, 1.0);  // normalised (R8)
  ASSERT_EQ(c[0].keys.size(), 2u);
  EXPECT_EQ(c[0].keys[0].input, 1.0);
  EXPECT_EQ(c[0].keys[0].output.x, 10.0);
  EXPECT_EQ(c[0].keys[1].input, 3.0);
  EXPECT_EQ(c[0].keys[1].output.x, 20.0);
  EXPECT_EQ(s.names.name(c[0].dataref), "t");
  EXPECT_EQ(c[1].keys[0].output.z, 3.0);
  EXPECT_EQ(c[1].keys[1].output.x, 4.0);
  // Static forms: v1 = v2 = 0, no dataref; the later key replaces the earlier (R2).
  EXPECT_EQ(c[2].dataref, kNoDataref);
  ASSERT_EQ(c[2].keys.size(), 1u);
  EXPECT_EQ(c[2].keys[0].output.x, 8.0);
  EXPECT_EQ(c[3].dataref, kNoDataref);
  ASSERT_EQ(c[3].keys.size(), 1u);
  EXPECT_EQ(c[3].keys[0].output.x, 2.0);
}

TEST(Obj8Parser, R2_KeysSortedStableLaterDuplicateWins) {
  Scene s(block("ANIM_rotate_begin 0 1 0 t\nANIM_rotate_key 10 1\nANIM_rotate_key 0 2\nANIM_rotate_key 10 3\n"
                "ANIM_rotate_key 5 4\nANIM_rotate_key 0 5\nANIM_rotate_end"));
  ASSERT_TRUE(s.ok()) << s.messages();
  const auto& k = s.model->commands[0].keys;
  ASSERT_EQ(k.size(), 3u);
  EXPECT_EQ(k[0].input, 0.0);
  EXPECT_EQ(k[0].output.x, 5.0);
  EXPECT_EQ(k[1].input, 5.0);
  EXPECT_EQ(k[2].input, 10.0);
  EXPECT_EQ(k[2].output.x, 3.0);
}

TEST(Obj8Parser, R2_OneKeyFromEqualInputs) {
  Scene s(block("ANIM_rotate 0 1 0 10 30 5 5"));
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(s.model->commands[0].keys.size(), 1u);
  EXPECT_EQ(s.model->commands[0].keys[0].input, 5.0);
  EXPECT_EQ(s.model->commands[0].keys[0].output.x, 30.0);
}

TEST(Obj8Parser, R4_LoopAttachesToNearestCommandInsideOrAfterTable) {
  Scene s(block("ANIM_rotate_begin 0 1 0 t\nANIM_rotate_key 0 0\nANIM_keyframe_loop 5\nANIM_rotate_key 1 1\nANIM_rotate_end\n"
                "ANIM_trans_begin u\nANIM_trans_key 0 0 0 0\nANIM_trans_end\nANIM_keyframe_loop 7\n"
                "ANIM_hide 0 1 t\nANIM_begin\nANIM_show 0 1 t\nANIM_end\nANIM_keyframe_loop 9"));
  ASSERT_TRUE(s.ok()) << s.messages();
  const auto& c = s.model->commands;
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].loop, 5.0);
  EXPECT_EQ(c[1].loop, 7.0);
  EXPECT_EQ(c[2].loop, 9.0);  // the nested block's show is not in this block
  EXPECT_EQ(c[3].loop, 0.0);
}

TEST(Obj8Parser, R5_NullAndArrayDatarefs) {
  Scene s(block("ANIM_rotate 0 1 0 0 1 0 1\nANIM_rotate 0 1 0 0 1 0 1 none\nANIM_rotate 0 1 0 0 1 0 1 no_ref\n"
                "ANIM_rotate 0 1 0 0 1 0 1 sim/a[2]\nANIM_rotate 0 1 0 0 1 0 1 sim/a[02]\nANIM_show 0 1\nANIM_trans_begin\nANIM_trans_key 0 0 0 0\nANIM_trans_end"));
  ASSERT_TRUE(s.ok()) << s.messages();
  const auto& c = s.model->commands;
  for (int i : {0, 1, 2, 5, 6}) EXPECT_EQ(c[i].dataref, kNoDataref) << i;
  EXPECT_EQ(s.names.name(c[3].dataref), "sim/a[2]");
  EXPECT_EQ(c[3].dataref, c[4].dataref);
  EXPECT_EQ(c[3].dataref_column, 27);
}

TEST(Obj8Parser, R5_InvalidDatarefNameWarnsAndReadsZero) {
  Scene s(block("ANIM_rotate 0 1 0 0 1 0 1 sim/a[x]"));
  ASSERT_TRUE(s.ok()) << s.messages();
  EXPECT_EQ(s.model->commands[0].dataref, kNoDataref);
  EXPECT_NE(s.messages().find("warning: 'sim/a[x]' is not a valid dataref name"), std::string::npos) << s.messages();
}

TEST(Obj8Parser, BlocksHaveParentsDepthAndParentCommandsBefore) {
  Scene s("ANIM_begin\nANIM_rotate 0 1 0 1 1\nANIM_begin\nANIM_trans 1 0 0 1 0 0\nANIM_end\nANIM_rotate 1 0 0 2 2\n"
          "ANIM_begin\nANIM_begin\nANIM_end\nANIM_end\nANIM_end\nANIM_begin\nANIM_end\n");
  ASSERT_TRUE(s.ok()) << s.messages();
  const auto& b = s.model->blocks;
  ASSERT_EQ(b.size(), 5u);
  EXPECT_EQ(b[0].parent, kNoBlock);
  EXPECT_EQ(b[1].parent, 0u);
  EXPECT_EQ(b[1].parent_commands_before, 1u);
  EXPECT_EQ(b[2].parent, 0u);
  EXPECT_EQ(b[2].parent_commands_before, 2u);
  EXPECT_EQ(b[3].parent, 2u);
  EXPECT_EQ(b[3].depth, 2u);
  EXPECT_EQ(b[4].parent, kNoBlock);
  EXPECT_EQ(b[0].commands, (std::vector<std::uint32_t>{0, 2}));
  EXPECT_EQ(b[1].commands, (std::vector<std::uint32_t>{1}));
}

TEST(Obj8Parser, EmptyInputIsAnEmptyModel) {
  Scene s("");
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s.model->blocks.empty());
}

}  // namespace
}  // namespace pb::obj8::test
