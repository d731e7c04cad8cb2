// R0b and R0c: every reader error names file, line and column and says what was expected.
#include "obj8_test_util.hpp"

namespace pb::obj8::test {
namespace {

struct Case {
  const char* name;
  std::string text;
  std::string where;   // "test.obj:L:C: error: "
  std::string saying;  // part of the message
};

class Obj8ParserError : public ::testing::TestWithParam<Case> {};

TEST_P(Obj8ParserError, NamesPlaceAndExpectation) {
  const Case& c = GetParam();
  Scene s(c.text);
  EXPECT_FALSE(s.ok());
  ASSERT_TRUE(s.diags.has_errors()) << c.name;
  std::string msg;
  for (const auto& d : s.diags.items())
    if (d.severity == Severity::error) {
      msg = d.format();
      break;
    }
  EXPECT_EQ(msg.rfind(c.where, 0), 0u) << msg;
  EXPECT_NE(msg.find(c.saying), std::string::npos) << msg;
  EXPECT_EQ(s.diags.error_count(), 1u) << "the first error stops the reader";
}

const Case kCases[] = {
    // R0c
    {"EndWithoutBegin", "ANIM_end\n", "test.obj:1:1: error: ", "ANIM_end with no open ANIM_begin"},
    {"BlockOpenAtEnd", "VT 1\nANIM_begin\nANIM_begin\nANIM_end\n", "test.obj:2:1: error: ", "still open at the end of input; expected ANIM_end"},
    {"RotateOutsideBlock", "ANIM_rotate 0 1 0 0 1 0 1 t\n", "test.obj:1:1: error: ", "ANIM_rotate outside ANIM_begin/ANIM_end"},
    {"ShowOutsideBlock", "  ANIM_show 0 1 t\n", "test.obj:1:3: error: ", "ANIM_show outside ANIM_begin/ANIM_end"},
    {"TableOutsideBlock", "ANIM_trans_begin t\n", "test.obj:1:1: error: ", "ANIM_trans_begin outside ANIM_begin"},
    {"LoopOutsideBlock", "ANIM_keyframe_loop 2\n", "test.obj:1:1: error: ", "outside ANIM_begin"},
    {"RotateKeyOutsideTable", block("ANIM_rotate_key 0 1"), "test.obj:2:1: error: ", "ANIM_rotate_key outside ANIM_rotate_begin/ANIM_rotate_end"},
    {"TransKeyOutsideTable", block("ANIM_trans_key 0 1 2 3"), "test.obj:2:1: error: ", "ANIM_trans_key outside ANIM_trans_begin/ANIM_trans_end"},
    {"TransKeyInRotateTable", block("ANIM_rotate_begin 0 1 0 t\nANIM_trans_key 0 1 2 3\nANIM_rotate_end"), "test.obj:3:1: error: ", "other kind"},
    {"RotateEndWithoutBegin", block("ANIM_rotate_end"), "test.obj:2:1: error: ", "ANIM_rotate_end with no open ANIM_rotate_begin"},
    {"TransEndWithoutBegin", block("ANIM_trans_end"), "test.obj:2:1: error: ", "ANIM_trans_end with no open ANIM_trans_begin"},
    {"TransEndClosesRotate", block("ANIM_rotate_begin 0 1 0 t\nANIM_rotate_key 0 1\nANIM_trans_end"), "test.obj:4:1: error: ", "ANIM_trans_end with no open"},
    {"TableWithoutKeys", block("ANIM_rotate_begin 0 1 0 t\nANIM_rotate_end"), "test.obj:3:1: error: ", "the key table of line 2 has no keys; expected at least one ANIM_rotate_key"},
    {"TransTableWithoutKeys", block("ANIM_trans_begin t\nANIM_trans_end"), "test.obj:3:1: error: ", "no keys; expected at least one ANIM_trans_key"},
    {"TableOpenAtEnd", "ANIM_begin\nANIM_rotate_begin 0 1 0 t\nANIM_rotate_key 0 1\n", "test.obj:2:1: error: ", "ANIM_rotate_begin of line 2 is still open at the end of input; expected ANIM_rotate_end"},
    {"EndInsideTable", "ANIM_begin\nANIM_rotate_begin 0 1 0 t\nANIM_end\n", "test.obj:3:1: error: ", "expected ANIM_rotate_key or ANIM_rotate_end"},
    {"ZeroAxisRotate", block("ANIM_rotate 0 0 0 0 90 0 1 t"), "test.obj:2:13: error: ", "rotation axis (0, 0, 0) has zero length"},
    {"ZeroAxisTable", block("ANIM_rotate_begin 0 0 -0 t\nANIM_rotate_key 0 0\nANIM_rotate_end"), "test.obj:2:19: error: ", "zero length"},
    {"NegativeLoop", block("ANIM_rotate 0 1 0 0 1 0 1 t\nANIM_keyframe_loop -1"), "test.obj:3:20: error: ", "loop length 0 or more, got -1"},
    {"LoopWithNothingBefore", block("ANIM_keyframe_loop 3"), "test.obj:2:1: error: ", "no animation command before it in its block"},
    {"LoopBeforeOwnCommandAfterChild", "ANIM_begin\nANIM_begin\nANIM_rotate 0 1 0 0 1 0 1 t\nANIM_end\nANIM_keyframe_loop 3\nANIM_end\n", "test.obj:5:1: error: ", "no animation command before it"},
    // R0b
    {"NotANumber", block("ANIM_rotate 0 1 0 0 abc 0 1 t"), "test.obj:2:21: error: ", "expected a number for r2"},
    {"ThreeDotNumber", block("ANIM_trans 0 0 0 1.2.3 0 0 0 1 t"), "test.obj:2:18: error: ", "expected a number for x2"},
    {"RotateTooFew", block("ANIM_rotate 0 1 0 0"), "test.obj:2:20: error: ", "expected r2: ANIM_rotate x y z r1 r2"},
    {"RotateSixNumbers", block("ANIM_rotate 0 1 0 0 90 1"), "test.obj:2:25: error: ", "expected v2"},
    {"TransTooFew", block("ANIM_trans 0 1 0 0 1"), "test.obj:2:21: error: ", "takes 6 numbers, got 5"},
    {"ShowTooFew", block("ANIM_show 1"), "test.obj:2:12: error: ", "expected v2: ANIM_show v1 v2"},
    {"HideNoNumbers", block("ANIM_hide"), "test.obj:2:10: error: ", "expected v1"},
    {"RotateBeginTooFew", block("ANIM_rotate_begin 0 1"), "test.obj:2:22: error: ", "expected z"},
    {"RotateKeyTooFew", block("ANIM_rotate_begin 0 1 0 t\nANIM_rotate_key 1\nANIM_rotate_end"), "test.obj:3:18: error: ", "expected angle"},
    {"TransKeyTooFew", block("ANIM_trans_begin t\nANIM_trans_key 1 2 3\nANIM_trans_end"), "test.obj:3:21: error: ", "expected z"},
    {"LoopNoNumber", block("ANIM_rotate 0 1 0 0 1 0 1 t\nANIM_keyframe_loop"), "test.obj:3:19: error: ", "expected loop"},
    {"TruncatedLine", "ANIM_begin\nANIM_rotate 0 1 0 0 90 0", "test.obj:2:25: error: ", "expected v2"},
    {"NanIsNotANumber", block("ANIM_show nan 1 t"), "test.obj:2:11: error: ", "expected a number for v1"},
    {"BadTris", block("TRIS 0 x"), "test.obj:2:8: error: ", "TRIS takes two whole numbers"},
};

INSTANTIATE_TEST_SUITE_P(R0bR0c, Obj8ParserError, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace pb::obj8::test
