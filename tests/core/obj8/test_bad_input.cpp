// Hostile input: a clear error or a clean skip, never a crash or a hang (R0, R0a, R0b).
#include <random>

#include "obj8_test_util.hpp"

namespace pb::obj8::test {
namespace {

constexpr std::size_t k10MB = 10u << 20;

TEST(Obj8BadInput, NulByteIsAClearError) {
  std::string text = block("ANIM_rotate 0 1 0 0 1 0 1 t");
  text.insert(text.find("ANIM_rotate") + 4, 1, '\0');
  Scene s(text);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(first_error(text), "test.obj:2:5: error: NUL byte in the input (binary data?); an OBJ8 file or snippet is text");
}

TEST(Obj8BadInput, NulByteInGeometryIsAnErrorToo) {
  std::string text = "I\n800\nOBJ\nVT 1 2 3";
  text += '\0';
  text += "\n";
  EXPECT_NE(first_error(text).find("test.obj:4:9: error: NUL byte"), std::string::npos) << first_error(text);
}

TEST(Obj8BadInput, TenMegabyteLineOfOneTokenIsOneWarning) {
  Scene s(std::string(k10MB, 'a'));
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(s.diags.items().size(), 1u);
  EXPECT_LT(s.diags.items()[0].message.size(), 200u) << "the token is cut in the message";
}

TEST(Obj8BadInput, TenMegabyteGeometryLineIsSkipped) {
  std::string text = "VT";
  while (text.size() < k10MB) text += " 0.125";
  Scene s(text + "\n" + block("ANIM_rotate 0 1 0 0 90 0 1 t"));
  ASSERT_TRUE(s.ok()) << s.messages();
  EXPECT_TRUE(s.diags.empty());
  EXPECT_EQ(s.model->commands.size(), 1u);
}

TEST(Obj8BadInput, TenMegabyteAnimationLineReadsItsFirstTokensOnly) {
  std::string line = "ANIM_rotate 0 1 0 0 90 0 1 t";
  while (line.size() < k10MB) line += " 7";
  Scene s(block(line));
  ASSERT_TRUE(s.ok()) << s.messages();
  EXPECT_NEAR(s.evaluate({{"t", 1}}).command_value(0).x, 90, 1e-9);
}

TEST(Obj8BadInput, TenMegabyteNumberTokenIsAnError) {
  std::string text = block("ANIM_show 0 " + std::string(k10MB, '9') + " t");
  std::string e = first_error(text);
  EXPECT_EQ(e.rfind("test.obj:2:13: error: expected a number for v2", 0), 0u) << e.substr(0, 200);
  EXPECT_LT(e.size(), 300u);
}

TEST(Obj8BadInput, TenMegabytesOfBlanksAndNewlines) {
  std::string text(k10MB, ' ');
  for (std::size_t i = 0; i < text.size(); i += 3) text[i] = '\n';
  Scene s(text);
  EXPECT_TRUE(s.ok());
}

TEST(Obj8BadInput, HugeRandomJunkNeverCrashes) {
  std::mt19937 rng(1234);
  const char alphabet[] = "ANIM_begin end rotate trans show hide key loop 0123456789.-e#\t\r\n \x01\xff[]";
  for (int round = 0; round < 20; ++round) {
    std::string text(200000, ' ');
    for (auto& c : text) c = alphabet[rng() % (sizeof alphabet - 1)];
    Scene s(text);
    if (!s.ok()) {
      EXPECT_TRUE(s.diags.has_errors());
      EXPECT_EQ(s.diags.items().back().severity, Severity::error);
    } else {
      auto ev = s.evaluate();
      for (BlockIndex b = 0; b < s.model->blocks.size(); ++b) (void)ev.frame(b);
    }
  }
}

TEST(Obj8BadInput, RandomBytesWithoutNulNeverCrash) {
  std::mt19937 rng(99);
  for (int round = 0; round < 20; ++round) {
    std::string text(100000, ' ');
    for (auto& c : text) c = static_cast<char>(1 + rng() % 255);
    Scene s(text);
    EXPECT_LE(s.diags.items().size(), 40u) << "warnings are capped";
  }
}

TEST(Obj8BadInput, DeepNestingIsFine) {
  std::string text;
  constexpr int kDepth = 100000;
  for (int i = 0; i < kDepth; ++i) text += "ANIM_begin\nANIM_rotate 0 0 1 1 1\n";
  for (int i = 0; i < kDepth; ++i) text += "ANIM_end\n";
  Scene s(text);
  ASSERT_TRUE(s.ok()) << s.messages();
  auto ev = s.evaluate();
  EXPECT_NEAR(ev.rotation_about(kDepth - 1, {0, 0, 1}), kDepth, 1e-6);  // R10, no recursion
}

TEST(Obj8BadInput, CarriageReturnsOnly) {
  Scene s(std::string(100000, '\r'));
  EXPECT_TRUE(s.ok());
}

}  // namespace
}  // namespace pb::obj8::test
