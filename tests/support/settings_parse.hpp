#pragma once
// For driver-settings tests: a device's YAML entry (as it stands under `devices.NAME:` of
// panel.yaml) read by a family's parse function, with every message the reader produced; and
// the table form every family uses for the entries it refuses (one row a refused entry, run by
// one parameterised test), so that a family's file holds its cases and not a copy of the checks.
#include <gtest/gtest.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/yaml_reader.hpp"

namespace pb::test {

template <class Settings>
struct ParsedSettings {
  std::optional<Settings> settings;
  std::string messages;  // Diagnostics::format(): "panel.yaml:LINE:COL: error: ..." lines
};

// parse_settings(yaml, "devices.pi", gpio::parse_gpio_settings)
template <class Parse>
auto parse_settings(const std::string& yaml, const std::string& path, Parse parse) {
  Diagnostics d;
  config::MapReader r(YAML::Load(yaml), "panel.yaml", d, path);
  r.allow({"driver"});  // what the registry reads before the family
  ParsedSettings<typename decltype(parse(r))::value_type> p;
  p.settings = parse(r);
  p.messages = d.format();
  return p;
}

template <class Settings>
bool has_message(const ParsedSettings<Settings>& p, const std::string& text) {
  return p.messages.find(text) != std::string::npos;
}

// The settings of an entry the family must accept. A refusal throws, with the messages: gtest
// fails the test and stops it there, as ASSERT_TRUE(settings) would.
template <class Parse>
auto accepted(const std::string& yaml, const std::string& path, Parse parse) {
  auto p = parse_settings(yaml, path, parse);
  if (!p.settings) throw std::runtime_error("the entry was refused:\n" + p.messages);
  return *std::move(p.settings);
}

// An entry the family refuses: no settings, messages holding each of `contains` and none of
// `lacks` (a message that must not stray to a neighbour) or, where `exactly` is given, all the
// messages to the letter (with their FILE:LINE:COL and newlines).
struct Refusal {
  std::string name;  // the case's name in the test list: .../Refuses.Entry/NAME
  std::string yaml;
  std::vector<std::string> contains = {};
  std::vector<std::string> lacks = {};
  std::optional<std::string> exactly = std::nullopt;
};

inline std::string refusal_name(const ::testing::TestParamInfo<Refusal>& info) { return info.param.name; }

template <class Parse>
void expect_refused(const Refusal& r, const std::string& path, Parse parse) {
  const auto p = parse_settings(r.yaml, path, parse);
  EXPECT_FALSE(p.settings) << r.yaml;
  for (const auto& text : r.contains) EXPECT_TRUE(has_message(p, text)) << p.messages;
  for (const auto& text : r.lacks) EXPECT_FALSE(has_message(p, text)) << p.messages;
  if (r.exactly) {
    EXPECT_EQ(p.messages, *r.exactly);
  }
}

// One family's reader (its parse function, and the path its entry stands at, devices.NAME),
// for the three things its tests do with an entry: read it, accept it, refuse it.
template <class Parse>
struct SettingsFamily {
  SettingsFamily(std::string p, Parse f) : path(std::move(p)), read(f) {}

  auto parse(const std::string& yaml) const { return parse_settings(yaml, path, read); }

  auto accept(const std::string& yaml) const { return accepted(yaml, path, read); }

  void expect_refused(const Refusal& r) const { test::expect_refused(r, path, read); }

  std::string path;
  Parse read;
};

}  // namespace pb::test

// A family's table of refused entries as its one parameterised test, each row a case named
// PREFIXSettings/PREFIXRefuses.Entry/ROW: PB_REFUSED_ENTRIES(Can, family, kRefusals);
#define PB_REFUSED_ENTRIES(PREFIX, FAMILY, TABLE)                                \
  class PREFIX##Refuses : public ::testing::TestWithParam<::pb::test::Refusal> {}; \
  TEST_P(PREFIX##Refuses, Entry) { FAMILY.expect_refused(GetParam()); }          \
  INSTANTIATE_TEST_SUITE_P(PREFIX##Settings, PREFIX##Refuses, ::testing::ValuesIn(TABLE), ::pb::test::refusal_name)
