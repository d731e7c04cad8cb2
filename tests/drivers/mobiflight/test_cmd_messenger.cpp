// CmdMessenger framing: the board's lines decoded (escapes, the CR/LF after each ';', garbage,
// overlong and malformed lines) and the host's commands built.
#include "drivers/mobiflight/cmd_messenger.hpp"

#include <gtest/gtest.h>

namespace pb::mobiflight {
namespace {

struct Fed {
  std::vector<Message> messages;
  std::vector<std::pair<DropReason, std::string>> drops;
};

Fed feed(Decoder& d, std::string_view bytes) {
  Fed f;
  d.feed(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()),
         [&](const Message& m) { f.messages.push_back(m); },
         [&](DropReason r, std::string_view what) { f.drops.emplace_back(r, std::string(what)); });
  return f;
}

TEST(Decoder, LinesAsTheFirmwareSendsThem) {
  Decoder d;
  auto f = feed(d, "10,MobiFlight Mega,MobiFlight Mega,SN-CB1-568,3.1.1,3.1.1;\r\n7,Btn1,0;\r\n17,OK;\r\n");
  ASSERT_EQ(f.messages.size(), 3u);
  EXPECT_EQ(f.messages[0].id, 10);
  EXPECT_EQ(f.messages[0].args, (std::vector<std::string>{"MobiFlight Mega", "MobiFlight Mega", "SN-CB1-568", "3.1.1", "3.1.1"}));
  EXPECT_EQ(f.messages[1].id, 7);
  EXPECT_EQ(f.messages[1].args, (std::vector<std::string>{"Btn1", "0"}));
  EXPECT_EQ(f.messages[2].args, (std::vector<std::string>{"OK"}));
  EXPECT_TRUE(f.drops.empty());
  EXPECT_EQ(d.messages(), 3u);
}

TEST(Decoder, BytesMayComeOneAtATime) {
  Decoder d;
  std::vector<Message> got;
  for (char c : std::string("6,Enc1,2;\r\n6,Enc1,0;")) {
    auto f = feed(d, std::string_view(&c, 1));
    got.insert(got.end(), f.messages.begin(), f.messages.end());
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].args, (std::vector<std::string>{"Enc1", "2"}));
  EXPECT_EQ(got[1].args, (std::vector<std::string>{"Enc1", "0"}));
}

TEST(Decoder, EscapesMakeSeparatorsLiteral) {
  Decoder d;
  auto f = feed(d, "5,a/,b/;c//d;");
  ASSERT_EQ(f.messages.size(), 1u);
  EXPECT_EQ(f.messages[0].args, (std::vector<std::string>{"a,b;c/d"}));
  // The firmware's unknown-command answer "n/a" is not escaped on its way out: read strictly.
  auto na = feed(d, "5,n/a;\r\n");
  ASSERT_EQ(na.messages.size(), 1u);
  EXPECT_EQ(na.messages[0].args, (std::vector<std::string>{"na"}));
}

TEST(Decoder, EmptyArgumentsAndNoArguments) {
  Decoder d;
  auto f = feed(d, "10;34;5,,x;");
  ASSERT_EQ(f.messages.size(), 3u);
  EXPECT_TRUE(f.messages[0].args.empty());
  EXPECT_EQ(f.messages[1].id, 34);
  EXPECT_EQ(f.messages[2].args, (std::vector<std::string>{"", "x"}));
}

TEST(Decoder, AFragmentAtOpenAndLoneSeparatorsAreDroppedOrIgnored) {
  Decoder d;
  // What a host that opens late reads first: the tail of a line.
  auto f = feed(d, ";\r\n;\r\nn1,0;\r\n7,Btn1,1;");
  ASSERT_EQ(f.messages.size(), 1u);
  EXPECT_EQ(f.messages[0].id, 7);
  ASSERT_EQ(f.drops.size(), 1u);
  EXPECT_EQ(f.drops[0].first, DropReason::malformed);
  EXPECT_EQ(f.drops[0].second, "n1,0");
}

TEST(Decoder, MalformedIdsAreDroppedOneByOne) {
  Decoder d;
  auto f = feed(d, "x;-1;256;1000;;7a,b;12 ;007,Btn1,0;");
  EXPECT_EQ(f.drops.size(), 6u);
  ASSERT_EQ(f.messages.size(), 1u);  // "007" is 7 (three digits)
  EXPECT_EQ(f.messages[0].id, 7);
  EXPECT_EQ(d.dropped(), 6u);
}

TEST(Decoder, ControlBytesAndHighBytesMakeAMessageGarbage) {
  Decoder d;
  const std::string garbage("\x00\xff\x13\x7f,1;\x80\x81;7,B\x01n,0;7,Btn1,0;", 27);
  auto f = feed(d, garbage);
  ASSERT_EQ(f.messages.size(), 1u);
  EXPECT_EQ(f.messages[0].args[0], "Btn1");
  EXPECT_EQ(f.drops.size(), 3u);
}

TEST(Decoder, AnOverlongLineIsSkippedToItsEndOnce) {
  Decoder d(16);
  auto f = feed(d, "10," + std::string(40, 'x') + "/;still,the,same;7,Btn1,0;");
  ASSERT_EQ(f.drops.size(), 1u);
  EXPECT_EQ(f.drops[0].first, DropReason::overlong);
  ASSERT_EQ(f.messages.size(), 1u);
  EXPECT_EQ(f.messages[0].id, 7);
  // The default takes a whole Mega config (1496 characters) in one kInfo.
  Decoder big;
  auto cfg = feed(big, "10," + std::string(1496, 'c') + ";");
  ASSERT_EQ(cfg.messages.size(), 1u);
  EXPECT_EQ(cfg.messages[0].args[0].size(), 1496u);
}

TEST(Decoder, ResetForgetsAHalfMessage) {
  Decoder d;
  feed(d, "7,Bt");
  d.reset();
  auto f = feed(d, "n1,0;7,Btn2,1;");
  EXPECT_EQ(f.drops.size(), 1u);
  ASSERT_EQ(f.messages.size(), 1u);
  EXPECT_EQ(f.messages[0].args[0], "Btn2");
}

TEST(CommandBuilder, NumbersRawAndEscapedText) {
  std::string out;
  CommandBuilder(out, 2).num(0).num(255).end();
  CommandBuilder(out, 25).num(1).escaped("a,b;c/d").end();
  CommandBuilder(out, 11).raw("1.22.Btn1:").end();
  CommandBuilder(out, 9).end();
  CommandBuilder(out, 3).num(-2147483647).end();
  EXPECT_EQ(out, "2,0,255;25,1,a/,b/;c//d;11,1.22.Btn1:;9;3,-2147483647;");
  EXPECT_EQ(escapes_needed("a,b;c/d"), 3u);
  EXPECT_EQ(escapes_needed("plain"), 0u);
}

TEST(CommandBuilder, WhatTheDecoderReadsBack) {
  std::string out;
  CommandBuilder(out, 25).num(0).escaped("x,y;z/").end();
  Decoder d;
  auto f = feed(d, out);
  ASSERT_EQ(f.messages.size(), 1u);
  EXPECT_EQ(f.messages[0].args, (std::vector<std::string>{"0", "x,y;z/"}));
}

}  // namespace
}  // namespace pb::mobiflight
