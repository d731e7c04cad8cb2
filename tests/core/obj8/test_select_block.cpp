// select_block: an output binds to a block by ANIM_begin line, TRIS offset, or dataref.
#include "obj8_test_util.hpp"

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
  auto miss = std::get<std::string>(pick({.line = 5}));
  EXPECT_NE(miss.find("no block begins (ANIM_begin) at line 5"), std::string::npos) << miss;
  EXPECT_NE(miss.find("block 1 (ANIM_begin at line 4)"), std::string::npos) << miss;
}

TEST_F(Obj8SelectBlock, ByTrisOffset) {
  EXPECT_EQ(std::get<BlockIndex>(pick({.tris_offset = 0})), 0u);
  EXPECT_EQ(std::get<BlockIndex>(pick({.tris_offset = 6})), 1u);  // the nested block, not its parent
  EXPECT_EQ(std::get<BlockIndex>(pick({.tris_offset = 12})), 2u);
  EXPECT_NE(std::get<std::string>(pick({.tris_offset = 3})).find("no block draws TRIS at offset 3"), std::string::npos);
}

TEST_F(Obj8SelectBlock, ByDatarefOwnCommandsOnly) {
  EXPECT_EQ(std::get<BlockIndex>(pick({.dataref = "a"})), 0u);
  auto two = std::get<std::string>(pick({.dataref = "b"}));
  EXPECT_NE(two.find("dataref 'b' matches 2 blocks: block 1 (ANIM_begin at line 4), block 2 (ANIM_begin at line 9)"),
            std::string::npos)
      << two;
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

}  // namespace
}  // namespace pb::obj8::test
