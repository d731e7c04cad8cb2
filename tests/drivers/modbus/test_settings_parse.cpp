// The YAML schema of a Modbus device: what it accepts, and errors at the exact FILE:LINE:COL.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>

#include "config/yaml_reader.hpp"
#include "drivers/modbus/settings.hpp"

namespace pb::modbus {
namespace {

struct Parsed {
  std::optional<ModbusSettings> settings;
  Diagnostics diags;
  std::string file;
  std::string text;
};

Parsed parse(const std::string& yaml) {
  static int n = 0;
  Parsed p;
  p.text = yaml;
  p.file = ::testing::TempDir() + "modbus_settings_" + std::to_string(::getpid()) + "_" + std::to_string(n++) + ".yaml";
  std::ofstream(p.file) << yaml;
  const YAML::Node root = YAML::LoadFile(p.file);
  std::remove(p.file.c_str());  // positions live in the nodes; the file has done its part
  config::MapReader r(root["devices"]["io"], p.file, p.diags, "devices.io");
  r.allow({"driver"});
  p.settings = parse_modbus_settings(r);
  return p;
}

// "FILE:LINE:COL" of the first occurrence of `needle` on 1-based line `line` of the text.
std::string at(const Parsed& p, int line, const std::string& needle) {
  std::size_t start = 0;
  for (int i = 1; i < line; ++i) start = p.text.find('\n', start) + 1;
  const auto col = p.text.find(needle, start) - start + 1;
  return p.file + ":" + std::to_string(line) + ":" + std::to_string(col);
}

const std::string kHead = "devices:\n  io:\n    driver: modbus\n    tcp: {host: 127.0.0.1, port: 1502}\n";

TEST(ModbusSettings, ReadsAFullDevice) {
  const auto p = parse(
      "devices:\n  io:\n    driver: modbus\n"
      "    rtu: {port: /dev/ttyUSB0, baud: 115200, parity: N, data_bits: 8, stop_bits: 2, rs485: true}\n"
      "    response_timeout_ms: 50\n    retries: 2\n    offline_after: 5\n"
      "    reconnect: { first_ms: 20, max_ms: 1000 }\n    merge_gap_registers: 4\n"
      "    units: [{id: 3, name: relays}, {id: 4}]\n"
      "    channels:\n"
      "      - {name: flaps, unit: 3, table: holding, address: 100, type: f32, word_order: CDAB, scale: 0.5, "
      "offset: 1, poll_hz: 20}\n"
      "      - {name: lamp, unit: 4, table: coil, address: 7, direction: output, min_period_ms: 40}\n"
      "      - {name: door, unit: 4, table: input, address: 9, bit: 3}\n");
  ASSERT_TRUE(p.settings) << p.diags.format();
  const auto& s = *p.settings;
  const auto& rtu = std::get<RtuBus>(s.bus);
  EXPECT_EQ(rtu.port, "/dev/ttyUSB0");
  EXPECT_EQ(rtu.baud, 115200);
  EXPECT_EQ(rtu.parity, 'N');
  EXPECT_EQ(rtu.stop_bits, 2);
  EXPECT_TRUE(rtu.rs485);
  EXPECT_EQ(s.response_timeout.count(), 50);
  EXPECT_EQ(s.retries, 2);
  EXPECT_EQ(s.offline_after, 5);
  EXPECT_EQ(s.merge_gap_registers, 4);
  ASSERT_EQ(s.units.size(), 2u);
  EXPECT_EQ(s.units[0].name, "relays");
  ASSERT_EQ(s.channels.size(), 3u);
  EXPECT_EQ(s.channels[0].type, ValueType::f32);
  EXPECT_EQ(s.channels[0].word_order, WordOrder::CDAB);
  EXPECT_EQ(s.channels[0].scale, 0.5);
  EXPECT_EQ(s.channels[0].poll_hz, 20);
  EXPECT_EQ(s.channels[1].direction, drivers::Direction::output);
  EXPECT_EQ(s.channels[1].min_period.count(), 40);
  EXPECT_EQ(s.channels[1].type, ValueType::boolean);
  EXPECT_EQ(s.channels[2].bit, 3);
}

TEST(ModbusSettings, UnitsNamedOnlyByChannelsExistImplicitly) {
  const auto p = parse(kHead + "    channels:\n      - {name: a, unit: 9, table: holding, address: 1}\n"
                               "      - {name: b, table: holding, address: 2}\n");
  ASSERT_TRUE(p.settings) << p.diags.format();
  ASSERT_EQ(p.settings->units.size(), 2u);
  EXPECT_EQ(p.settings->units[0].id, 1);
  EXPECT_EQ(p.settings->units[1].id, 9);
}

TEST(ModbusSettings, OverlappingChannelsNameBoth) {
  const auto p = parse(kHead + "    channels:\n      - {name: a, table: holding, address: 100, type: u32}\n"
                               "      - {name: b, table: holding, address: 101}\n");
  ASSERT_FALSE(p.settings);
  ASSERT_EQ(p.diags.items().size(), 1u);
  EXPECT_EQ(p.diags.items()[0].format(),
            at(p, 7, "101") + ": error: devices.io.channels[1].address: 'b' (unit 1 holding 101) overlaps "
                              "devices.io.channels[0] 'a' (unit 1 holding 100..101)");
}

TEST(ModbusSettings, DistinctBitsOfOneRegisterDoNotOverlapButTheSameBitDoes) {
  const auto ok = parse(kHead + "    channels:\n      - {name: a, table: input, address: 5, bit: 0}\n"
                                "      - {name: b, table: input, address: 5, bit: 1}\n");
  EXPECT_TRUE(ok.settings) << ok.diags.format();
  const auto bad = parse(kHead + "    channels:\n      - {name: a, table: input, address: 5, bit: 1}\n"
                                 "      - {name: b, table: input, address: 5, bit: 1}\n");
  EXPECT_FALSE(bad.settings);
}

TEST(ModbusSettings, SameAddressInAnotherUnitOrTableIsFine) {
  const auto p = parse(kHead + "    channels:\n      - {name: a, table: holding, address: 5}\n"
                               "      - {name: b, table: input, address: 5}\n"
                               "      - {name: c, unit: 2, table: holding, address: 5}\n");
  EXPECT_TRUE(p.settings) << p.diags.format();
}

TEST(ModbusSettings, UnknownWordOrderListsTheValidOnes) {
  const auto p = parse(kHead + "    channels:\n      - {name: a, table: holding, address: 1, type: u32, word_order: ADCB}\n");
  ASSERT_EQ(p.diags.items().size(), 1u);
  EXPECT_EQ(p.diags.items()[0].where.line, 6);
  EXPECT_NE(p.diags.items()[0].message.find("valid: ABCD, CDAB, BADC or DCBA"), std::string::npos);
  EXPECT_EQ(p.diags.items()[0].format().substr(0, at(p, 6, "ADCB").size()), at(p, 6, "ADCB"));
}

TEST(ModbusSettings, NeedsExactlyOneBus) {
  const auto p = parse("devices:\n  io:\n    driver: modbus\n    channels:\n      - {name: a, table: coil, address: 1}\n");
  ASSERT_EQ(p.diags.items().size(), 1u);
  EXPECT_EQ(p.diags.items()[0].where.line, 3);
  EXPECT_NE(p.diags.items()[0].message.find("needs exactly one bus"), std::string::npos);
}

TEST(ModbusSettings, UnknownKeySuggestsTheClosest) {
  const auto p = parse(kHead + "    channels:\n      - {name: a, table: holding, adress: 1}\n");
  ASSERT_FALSE(p.settings);
  bool found = false;
  for (const auto& d : p.diags.items())
    if (d.format().rfind(at(p, 6, "adress") + ": error: devices.io.channels[0]: unknown key 'adress' (did you "
                                              "mean 'address'?)", 0) == 0)
      found = true;
  EXPECT_TRUE(found) << p.diags.format();
}

TEST(ModbusSettings, DuplicateChannelName) {
  const auto p = parse(kHead + "    channels:\n      - {name: a, table: holding, address: 1}\n"
                               "      - {name: a, table: holding, address: 2}\n");
  ASSERT_EQ(p.diags.items().size(), 1u);
  EXPECT_EQ(p.diags.items()[0].where.line, 7);
  EXPECT_NE(p.diags.items()[0].message.find("'a' is already the name of devices.io.channels[0]"), std::string::npos);
}

TEST(ModbusSettings, PollRateOnAnOutputIsAnError) {
  const auto p = parse(kHead + "    channels:\n      - {name: a, table: coil, address: 1, direction: output, poll_hz: 5}\n");
  ASSERT_EQ(p.diags.items().size(), 1u);
  EXPECT_EQ(p.diags.items()[0].where.line, 6);
}

// An entry with one error: the message to the letter, after the FILE:LINE:COL of `needle` on
// `line`.
struct OneError {
  std::string name;
  std::string yaml;
  int line = 0;
  std::string needle;
  std::string message;  // ": error: ..."
};

const std::vector<OneError> kOneError = {
    {"AddressOutOfRange", kHead + "    channels:\n      - {name: a, table: holding, address: 70000}\n", 6, "70000",
     ": error: devices.io.channels[0].address: 70000 is out of range; valid: from 0 to 65535"},
    {"ChannelSpanMustFitBelow65536", kHead + "    channels:\n      - {name: a, table: holding, address: 65534, type: f64}\n",
     6, "65534",
     ": error: devices.io.channels[0].address: a f64 needs 4 registers, 65534..65537 ends past 65535; valid: 0..65532"},
    {"UnknownTypeListsTheValidOnes", kHead + "    channels:\n      - {name: a, table: holding, address: 1, type: u24}\n",
     6, "u24",
     ": error: devices.io.channels[0].type: unknown value 'u24' (did you mean 'u64'?); valid: bool, u16, s16, u32, s32, "
     "f32, u64, s64 or f64"},
    {"UnknownTableListsTheValidOnes", kHead + "    channels:\n      - {name: a, table: holdings, address: 1}\n", 6,
     "holdings",
     ": error: devices.io.channels[0].table: unknown value 'holdings' (did you mean 'holding'?); valid: coil, discrete, "
     "input or holding"},
    {"OutputOnAReadOnlyTable", kHead + "    channels:\n      - {name: a, table: input, address: 1, direction: output}\n",
     6, "output",
     ": error: devices.io.channels[0].direction: the input table is read-only; outputs use holding or coil"},
    {"UnitNotDeclared",
     kHead + "    units: [{id: 1}, {id: 2}]\n    channels:\n      - {name: a, unit: 3, table: holding, address: 1}\n", 7,
     "3,", ": error: devices.io.channels[0].unit: unit 3 is not declared in units; declared: 1, 2"},
    {"RtuUnitIdRange",
     "devices:\n  io:\n    rtu: {port: /dev/ttyUSB0}\n    channels:\n      - {name: a, unit: 0, table: holding, address: 1}\n",
     5, "0,", ": error: devices.io.channels[0].unit: 0 is out of range; valid: from 1 to 247"},
    {"TypeOnACoilMustBeBool", kHead + "    channels:\n      - {name: a, table: coil, address: 1, type: u16}\n", 6, "u16",
     ": error: devices.io.channels[0].type: a single bit (coil) has type bool, got u16"},
};

class ModbusOneError : public ::testing::TestWithParam<OneError> {};

TEST_P(ModbusOneError, AtItsLineAndColumn) {
  const auto& c = GetParam();
  const auto p = parse(c.yaml);
  ASSERT_EQ(p.diags.items().size(), 1u);
  EXPECT_EQ(p.diags.items()[0].format(), at(p, c.line, c.needle) + c.message);
}

INSTANTIATE_TEST_SUITE_P(ModbusSettings, ModbusOneError, ::testing::ValuesIn(kOneError),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace pb::modbus
