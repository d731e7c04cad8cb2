// One source of truth for the panel file's keys: the readers read through the key tables
// (config/section_keys.hpp), config/panel.schema.json and the README's key reference are written
// from them, and every key of every table is read from a valid panel here. A key a reader
// accepts is in the schema and the README; a key in neither is refused.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "config/panel_keys.hpp"
#include "daemon/families/families.hpp"
#include "daemon/runtime/panel_runtime.hpp"
#include "daemon/commands/schema/panel_schema.hpp"
#include "daemon/validate/panel_check.hpp"
#include "panel_text.hpp"

namespace pb::config {
namespace {

namespace fs = std::filesystem;
using test::Lines;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(KeyTables, AReaderAskingForAnUndeclaredKeyIsABug) {
  Diagnostics d;
  MapReader r(YAML::Load("slew: 3\n"), "p.yaml", d, "outputs[0]", &output_keys());
  EXPECT_EQ(r.number("slew"), 3.0);
  EXPECT_THROW(r.number("slw"), std::logic_error);
  EXPECT_THROW(r.has("speed"), std::logic_error);
}

TEST(KeyTables, RangesAndChoicesComeFromTheTable) {
  Diagnostics d;
  MapReader r(YAML::Load("smooth: 61\nmode: axs\n"), "p.yaml", d, "inputs[0]", &axis_input_keys());
  EXPECT_FALSE(r.number("smooth"));
  EXPECT_FALSE(r.choice("mode"));
  EXPECT_EQ(test::lines_of(d), (Lines{"p.yaml:1:9: error: inputs[0].smooth: 61 is out of range; valid: from 0 to 60",
                                      "p.yaml:2:7: error: inputs[0].mode: unknown value 'axs' (did you mean 'axis'?); "
                                      "valid: axis"}));
}

TEST(KeyTables, UnknownKeysListTheTablesKeysAndAFamilyTableImpliesDriver) {
  Diagnostics d;
  MapReader r(YAML::Load("driver: pca9685\nbus: 1\nfrequncy: 50\n"), "p.yaml", d, "devices.s",
              daemon::find_driver_family("pca9685")->keys);
  r.finish();
  EXPECT_EQ(test::lines_of(d),
            Lines{"p.yaml:3:1: error: devices.s: unknown key 'frequncy' (did you mean 'frequency'?); valid keys: "
                  "address, bus, driver, frequency, invert, on_stop, oscillator, output_drive, outputs, reconnect or "
                  "reconnect_ms"});
}

// Every key of every table is read, present, from the valid panels (the examples and the
// fixtures): the readers accept all of them, and a key nobody reads cannot hide in a table.
std::set<std::pair<std::string, std::string>>* g_seen = nullptr;
void observe(const KeyTable& t, std::string_view key) { g_seen->emplace(std::string(t.id), std::string(key)); }

TEST(KeyTables, EveryKeyIsReadFromAValidPanel) {
  std::set<std::pair<std::string, std::string>> seen;
  g_seen = &seen;
  set_key_observer(&observe);
  std::vector<fs::path> panels;
  for (const auto& dir : {fs::path(PB_SOURCE_DIR) / "config/examples", fs::path(PB_SOURCE_DIR) / "tests/config/fixtures/valid"})
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".yaml") panels.push_back(e.path());
  ASSERT_GE(panels.size(), 8u);
  for (const auto& p : panels) {
    Diagnostics d;
    auto cfg = load_panel(p.string(), d);
    ASSERT_TRUE(cfg) << d.format();
    boost::asio::io_context loop;
    EXPECT_TRUE(daemon::check_panel(*cfg, loop, d).ok) << p << "\n" << d.format();
  }
  set_key_observer(nullptr);
  std::vector<std::string> missing;
  for (const auto& placed : daemon::every_key_table())
    for (const auto& k : placed.table->keys)
      if (!seen.count({std::string(placed.table->id), std::string(k.name)}))
        missing.push_back((placed.path.empty() ? "" : placed.path + ".") + std::string(k.name));
  EXPECT_EQ(missing, std::vector<std::string>{}) << "keys no valid panel has: add them to fixtures/valid";
}

TEST(KeyTables, TheCommittedSchemaIsTheGeneratedOne) {
  const auto committed = slurp(fs::path(PB_SOURCE_DIR) / "config/panel.schema.json");
  EXPECT_TRUE(committed == daemon::panel_schema_json())
      << "config/panel.schema.json is out of date: build/bin/panelbridge schema > config/panel.schema.json";
}

TEST(KeyTables, EverySchemaDefinitionHasExactlyItsTablesKeys) {
  const auto schema = nlohmann::json::parse(slurp(fs::path(PB_SOURCE_DIR) / "config/panel.schema.json"));
  auto keys_of = [](const nlohmann::json& object_schema) {
    // A section with a scalar short form is oneOf [the scalar, the object].
    const auto& o = object_schema.contains("properties") ? object_schema : object_schema["oneOf"][1];
    std::set<std::string> out;
    for (const auto& [k, v] : o["properties"].items()) out.insert(k);
    return out;
  };
  for (const auto& placed : daemon::every_key_table()) {
    const auto& t = *placed.table;
    const auto names = t.names();
    const std::set<std::string> want(names.begin(), names.end());
    const auto& def = &t == &panel_keys() ? schema : schema["definitions"][std::string(t.id)];
    EXPECT_EQ(keys_of(def), want) << t.id;
  }
  // The device definition knows every family.
  std::set<std::string> families;
  for (const auto& f : daemon::driver_families()) families.insert(f.name);
  std::set<std::string> in_schema;
  for (const auto& n : schema["definitions"]["device"]["properties"]["driver"]["enum"]) in_schema.insert(n);
  EXPECT_EQ(in_schema, families);
}

TEST(KeyTables, EveryFamilyHasATable) {
  for (const auto& f : daemon::driver_families()) {
    ASSERT_NE(f.keys, nullptr) << f.name;
    EXPECT_EQ(f.keys->family, f.name);
  }
}

}  // namespace
}  // namespace pb::config
