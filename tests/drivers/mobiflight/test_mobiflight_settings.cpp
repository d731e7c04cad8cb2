// The YAML device entry of a MobiFlight board: the issue's keys, what each board: entry becomes
// in the board's config text, and the FILE:LINE:COL messages for what is not valid.
#include "drivers/mobiflight/mobiflight_settings.hpp"

#include <gtest/gtest.h>

#include "support/settings_parse.hpp"

namespace pb::mobiflight {
namespace {

const test::SettingsFamily family{"devices.mega", parse_mobiflight_settings};

const char* kIssueExample = R"(driver: mobiflight
port: /dev/serial/by-id/usb-Arduino__www.arduino.cc__0042_85734323430351F0B1E1-if00
board:
  - { button: Btn1, pin: 22 }
  - { encoder: Enc1, pins: [24, 26], type: 1 }
  - { analog: Pot1, pin: A0, sensitivity: 5 }
  - { output: Led1, pin: 13 }
  - { servo: Servo1, pin: 9 }
  - { stepper: St1, pins: [30, 31, 32, 33], home: 34 }
  - { segment: Com1, pins: { data: 40, clk: 41, cs: 42 }, digits: 8, brightness: 10 }
  - { lcd: Lcd1, address: 0x27, columns: 16, lines: 2 }
)";

TEST(MobiFlightSettings, TheIssuesExampleBecomesTheFirmwaresConfigText) {
  const auto s = family.accept(kIssueExample);
  EXPECT_EQ(s.port, "/dev/serial/by-id/usb-Arduino__www.arduino.cc__0042_85734323430351F0B1E1-if00");
  ASSERT_TRUE(s.board);
  ASSERT_EQ(s.board->size(), 8u);
  std::string why;
  auto c = desired_config(*s.board, "MobiFlight Mega", &why);
  ASSERT_TRUE(c) << why;
  EXPECT_EQ(c->text(),
            "1.22.Btn1:8.24.26.1.Enc1:18.54.5.Pot1:3.13.Led1:6.9.Servo1:15.30.31.32.33.34.0.0.0.0.St1:"
            "16.0.40.42.41.10.1.Com1:7.39.16.2.Lcd1:");
  EXPECT_EQ((*s.board)[6].digits, 8);
  EXPECT_EQ((*s.board)[0].pos.line, 4);
  // On an Uno the same A0 is pin 14.
  auto uno = desired_config(*s.board, "MobiFlight Uno", &why);
  ASSERT_TRUE(uno) << why;
  EXPECT_NE(uno->text().find(":18.14.5.Pot1:"), std::string::npos);
}

TEST(MobiFlightSettings, MatchBySerialAndTheOtherKinds) {
  const auto s = family.accept(R"(driver: mobiflight
match: { serial: SN-CB1-568 }
board:
  - { stepper: St2, pins: [33, 34], speed: 600, accel: 1200, idle_off: true, backlash: 3 }
  - { stepper: St3, pins: [5, 6, 7, 8], mode: half }
  - { segment: Xpdr, pins: { data: 2, clk: 3 }, chip: tm1637, digits: 4, brightness: 7 }
  - { segment: Alt, pins: { data: 40, clk: 41, cs: 42 }, modules: 2 }
  - { analog: Flaps, pin: A3, pullup: true }
  - { outputshifter: Sr1, pins: { latch: 10, clock: 11, data: 12 }, modules: 2 }
  - { inputshifter: Sh1, pins: { latch: 14, clock: 15, data: 16 } }
  - { diginmux: Mux1, pins: { data: 50, select: [22, 23, 24, 25] }, channels: 8 }
  - { encoder: Hdg, pins: [A1, A2] }
reconnect: { first_ms: 100, max_ms: 2000 }
)");
  EXPECT_EQ(s.match_serial, "SN-CB1-568");
  EXPECT_FALSE(s.port);
  EXPECT_EQ(s.reconnect.first.count(), 100);
  std::string why;
  auto c = desired_config(*s.board, "MobiFlight Mega", &why);
  ASSERT_TRUE(c) << why;
  EXPECT_EQ(c->text(),
            "15.33.34.0.0.0.2.3.1.0.St2:15.5.6.7.8.0.1.0.0.0.St3:16.253.2.0.3.7.1.Xpdr:16.0.40.42.41.15.2.Alt:"
            "11.57.5.Flaps:10.10.11.12.2.Sr1:12.14.15.16.1.Sh1:14.50.22.23.24.25.1.Mux1:8.55.56.0.Hdg:");
  EXPECT_EQ((*s.board)[0].speed, 600);
  EXPECT_EQ((*s.board)[0].accel, 1200);
  EXPECT_EQ((*s.board)[2].digits, 4);
  EXPECT_EQ((*s.board)[3].modules, 2);
}

TEST(MobiFlightSettings, WithoutBoardTheBoardsOwnConfigIsUsed) {
  const auto s = family.accept("driver: mobiflight\nport: /dev/ttyACM0\n");
  EXPECT_FALSE(s.board);
  EXPECT_EQ(s.reconnect.first.count(), 500);
}

TEST(MobiFlightSettings, PortOrMatchAndUnknownKeys) {
  auto none = family.parse("driver: mobiflight\n");
  EXPECT_FALSE(none.settings);
  EXPECT_TRUE(test::has_message(none, "panel.yaml:1:1: error: devices.mega: a mobiflight device needs `port:`")) << none.messages;
  auto both = family.parse("driver: mobiflight\nport: /dev/ttyACM0\nmatch: { serial: SN-1 }\n");
  EXPECT_TRUE(test::has_message(both, "panel.yaml:3:8: error: devices.mega.match: names the board by its serial; with `port:`")) << both.messages;
  auto typo = family.parse("driver: mobiflight\nprot: /dev/ttyACM0\nmatch: { serail: SN-1 }\n");
  EXPECT_TRUE(test::has_message(typo, "panel.yaml:2:1: error: devices.mega: unknown key 'prot' (did you mean 'port'?)")) << typo.messages;
  EXPECT_TRUE(test::has_message(typo, "panel.yaml:3:10: error: devices.mega.match: unknown key 'serail' (did you mean 'serial'?)")) << typo.messages;
  auto relative = family.parse("driver: mobiflight\nport: ttyACM0\n");
  EXPECT_TRUE(test::has_message(relative, "panel.yaml:2:7: error: devices.mega.port: expected a device path")) << relative.messages;
}

// Each entry refused, with the texts its messages must hold: every bad board entry at its own
// line and column.
const std::vector<test::Refusal> kRefusals = {
    {.name = "BoardEntriesSayWhatIsWrongWhere",
     .yaml = R"(driver: mobiflight
port: /dev/ttyACM0
board:
  - { buton: Btn1, pin: 22 }
  - { button: Btn2, pin: B3 }
  - { button: Btn3, pin: 22, pull: up }
  - { servo: S1, output: L1, pin: 9 }
  - { encoder: Enc1, pins: [24] }
  - { lcd: Lcd1, address: 0x27, columns: 40, lines: 4 }
  - { button: "a.b", pin: 7 }
  - { stepper: St1, pins: [1, 2], mode: half }
  - { segment: Com1, pins: { data: 40, clk: 41 } }
)",
     .contains = {"panel.yaml:4:5: error: devices.mega.board[0]: a board entry starts with its kind and name, e.g. { button: Btn1, pin: 22 }; kinds: button, encoder, analog, output, servo, stepper, segment, lcd, outputshifter, inputshifter, diginmux (did you mean 'button'?)",
                  "panel.yaml:5:26: error: devices.mega.board[1].pin: expected a pin number 0..255 or A0..A15, got 'B3'",
                  "panel.yaml:6:30: error: devices.mega.board[2]: unknown key 'pull'",
                  "panel.yaml:7:14: error: devices.mega.board[3].servo: an entry is one device, but it names output L1 and servo S1",
                  "panel.yaml:8:28: error: devices.mega.board[4].pins: expected the two pins [a, b]",
                  "panel.yaml:9:42: error: devices.mega.board[5].columns: a 40x4 LCD takes 160 characters per update; the firmware's 96-byte command buffer takes at most 89 (e.g. 20x4)",
                  "panel.yaml:10:15: error: devices.mega.board[6].button: 'a.b' has '.'",
                  "panel.yaml:11:41: error: devices.mega.board[7].mode: mode half takes four pins",
                  "panel.yaml:12:28: error: devices.mega.board[8].pins: missing required key 'cs'"}},
    {.name = "TwoDevicesOnOnePinOrWithOneNameAreErrors",
     .yaml = R"(driver: mobiflight
port: /dev/ttyACM0
board:
  - { button: Btn1, pin: 22 }
  - { output: Led1, pin: 22 }
  - { button: Btn1, pin: 23 }
)",
     .contains = {"panel.yaml:5:5: error: devices.mega.board: pin 22 of output Led1 is already used by button Btn1",
                  "panel.yaml:6:5: error: devices.mega.board: two button devices named 'Btn1' (line 4)"}},
    {.name = "RangesNameWhatIsValid",
     .yaml = R"(driver: mobiflight
port: /dev/ttyACM0
board:
  - { encoder: Enc1, pins: [24, 26], type: 5 }
  - { analog: Pot1, pin: A0, sensitivity: 300 }
  - { segment: Com1, pins: { data: 40, clk: 41, cs: 42 }, digits: 9 }
  - { lcd: Lcd1, address: 0x90, columns: 16, lines: 2 }
)",
     .contains = {"panel.yaml:4:44: error: devices.mega.board[0].type: 5 is out of range; valid: from 0 to 4",
                  "panel.yaml:5:43: error: devices.mega.board[1].sensitivity: 300 is out of range",
                  "panel.yaml:6:67: error: devices.mega.board[2].digits: 9 is out of range",
                  "panel.yaml:7:27: error: devices.mega.board[3].address: 0x90 is out of range"}},
};

PB_REFUSED_ENTRIES(MobiFlight, family, kRefusals);

TEST(MobiFlightSettings, AnAnalogPinTheBoardDoesNotHave) {
  const auto s = family.accept("driver: mobiflight\nport: /dev/ttyACM0\nboard:\n  - { analog: Pot1, pin: A12 }\n");
  std::string why;
  EXPECT_TRUE(desired_config(*s.board, "MobiFlight Mega", &why));
  EXPECT_FALSE(desired_config(*s.board, "MobiFlight Uno", &why));
  EXPECT_EQ(why, "analog Pot1 (line 4): pin A12 is not on a 'MobiFlight Uno' board; give its pin number");
}

}  // namespace
}  // namespace pb::mobiflight
