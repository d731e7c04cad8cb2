// The YAML device entry of a CAN device: what is accepted, and the messages for what is not.
#include "drivers/can/can_settings.hpp"

#include <gtest/gtest.h>

#include "support/settings_parse.hpp"

namespace pb::can {
namespace {

const test::SettingsFamily family{"devices.ped", parse_can_settings};


TEST(CanSettings, FullEntry) {
  const auto s = family.accept(
      "driver: can\ninterface: vcan0\nfd: false\nreconnect: { first_ms: 100, max_ms: 2000 }\n"
      "signals:\n"
      "  - { name: flaps, id: 0x120, start_bit: 0, length: 12, scale: 0.1, min: 0, max: 40, timeout: 0.5 }\n"
      "  - { name: gear, id: 0x120, start_bit: 12, length: 1 }\n"
      "  - { name: qnh, id: 0x18FF0010, extended: true, mask: 0x1FFFFF00, start_bit: 15, length: 16,\n"
      "      byte_order: motorola, signed: true, offset: 900, dlc: 4, direction: output, period: 1 }\n"
      "canaerospace: { node_id: 10, from_node: 3, timeout: 1.5, period: 0.1 }\n");
  EXPECT_EQ(s.interface, "vcan0");
  EXPECT_FALSE(s.fd);
  EXPECT_EQ(s.reconnect.first.count(), 100);
  ASSERT_EQ(s.frames.size(), 2u);
  EXPECT_EQ(s.frames[0].spec.id, (CanId{0x120, false}));
  EXPECT_EQ(s.frames[0].mask, 0x7FFu);
  ASSERT_EQ(s.frames[0].spec.signals.size(), 2u);
  EXPECT_DOUBLE_EQ(s.frames[0].spec.signals[0].scaling.scale, 0.1);
  EXPECT_EQ(s.frames[0].uses[0].timeout, 0.5);
  EXPECT_EQ(s.frames[1].spec.id, (CanId{0x18FF0010, true}));
  EXPECT_EQ(s.frames[1].mask, 0x1FFFFF00u);
  EXPECT_EQ(s.frames[1].spec.length, 4u);
  EXPECT_EQ(s.frames[1].spec.signals[0].field.order, ByteOrder::motorola);
  EXPECT_TRUE(s.frames[1].spec.signals[0].scaling.is_signed);
  EXPECT_EQ(s.frames[1].uses[0].direction, SignalDirection::output);
  EXPECT_EQ(s.frames[1].uses[0].period, 1.0);
  ASSERT_TRUE(s.canaerospace);
  EXPECT_EQ(s.canaerospace->node_id, 10);
  EXPECT_EQ(s.canaerospace->from_node, 3);
  EXPECT_EQ(s.canaerospace->timeout, 1.5);
  EXPECT_EQ(find_signal(s, "gear"), (std::pair<std::size_t, std::size_t>{0, 1}));
  EXPECT_FALSE(find_signal(s, "nope"));
}

TEST(CanSettings, StandardIdRangeAndFdLengths) {
  auto p = family.parse("interface: can0\nsignals: [{ name: a, id: 0x800, start_bit: 0, length: 8 }]\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(test::has_message(p, "devices.ped.signals[0].id")) << p.messages;
  p = family.parse("interface: can0\nsignals: [{ name: a, id: 0x10, dlc: 64, start_bit: 500, length: 8 }]\n");
  EXPECT_TRUE(test::has_message(p, "64 needs fd: true")) << p.messages;
  p = family.parse("interface: can0\nfd: true\nsignals: [{ name: a, id: 0x10, dlc: 64, start_bit: 500, length: 8 }]\n");
  EXPECT_TRUE(p.settings) << p.messages;
}

TEST(CanSettings, TimeoutOnlyOnInputsPeriodOnlyOnOutputs) {
  auto p = family.parse("interface: can0\nsignals: [{ name: a, id: 1, start_bit: 0, length: 8, direction: output, timeout: 1 }]\n");
  EXPECT_TRUE(test::has_message(p, "only input signals go stale")) << p.messages;
  p = family.parse("interface: can0\nsignals: [{ name: a, id: 1, start_bit: 0, length: 8, period: 1 }]\n");
  EXPECT_TRUE(test::has_message(p, "only output signals are sent")) << p.messages;
}

TEST(CanSettings, MultiplexerPages) {
  const auto s = family.accept(
      "interface: can0\n"
      "signals:\n"
      "  - { name: page, id: 0x200, start_bit: 0, length: 8, multiplexer: true }\n"
      "  - { name: x, id: 0x200, start_bit: 8, length: 16, mux: 1 }\n"
      "  - { name: y, id: 0x200, start_bit: 8, length: 16, mux: 2 }\n");
  EXPECT_EQ(s.frames.size(), 1u);
  EXPECT_EQ(s.frames[0].spec.signals[2].mux_value, 2u);
}

// Each entry refused, with the texts its messages must hold.
const std::vector<test::Refusal> kRefusals = {
    {.name = "InterfaceIsRequired", .yaml = "driver: can\n", .contains = {"missing required key 'interface'"}},
    {.name = "OverlapIsReportedAtTheLaterSignal",
     .yaml = "interface: can0\n"
             "signals:\n"
             "  - { name: a, id: 0x100, start_bit: 0, length: 12 }\n"
             "  - { name: b, id: 0x100, start_bit: 8, length: 8 }\n",
     .contains = {"panel.yaml:4:5: error: devices.ped.signals[1]: signal 'b' overlaps signal 'a' at bit 11"}},
    {.name = "BitsPastTheFrame",
     .yaml = "interface: can0\n"
             "signals:\n"
             "  - { name: a, id: 0x100, dlc: 2, start_bit: 7, length: 16, byte_order: motorola }\n"
             "  - { name: b, id: 0x101, dlc: 2, start_bit: 12, length: 8 }\n",
     .contains = {"panel.yaml:4:5: error: devices.ped.signals[1]: signal 'b' (start bit 12, length 8) runs past the "
                  "frame's 2 bytes (bits 0..15)"},
     .lacks = {"signal 'a'"}},
    {.name = "OneLengthPerFrameAndUniqueNames",
     .yaml = "interface: can0\n"
             "signals:\n"
             "  - { name: a, id: 0x100, dlc: 8, start_bit: 0, length: 8 }\n"
             "  - { name: a, id: 0x100, dlc: 4, start_bit: 8, length: 8 }\n",
     .contains = {"dlc 4 differs from the 8 given by signal 'a'", "signal name 'a' is already used"}},
    {.name = "UnknownKeysAndChoicesSuggest",
     .yaml = "interface: can0\nsignals: [{ name: a, id: 1, start_bit: 0, lenght: 8, byte_order: big }]\n",
     .contains = {"length", "intel"}},
    {.name = "CanaerospaceNodeIdRange",
     .yaml = "interface: can0\ncanaerospace: { node_id: 300 }\n",
     .contains = {"devices.ped.canaerospace.node_id"}},
    {.name = "ProfileNamesAreReserved",
     .yaml = "interface: can0\nsignals: [{ name: canaerospace.heading, id: 1, start_bit: 0, length: 8 }]\n",
     .contains = {"are the CANaerospace profile's channels"}},
};

PB_REFUSED_ENTRIES(Can, family, kRefusals);

}  // namespace
}  // namespace pb::can
