// Every example panel shipped in config/examples/ passes `panelbridge check` (the folder is
// listed when the test runs, so a new example is covered without touching this file).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "run_panelbridge.hpp"

namespace pb::config {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> example_panels() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(fs::path(PB_SOURCE_DIR) / "config" / "examples"))
    if (e.path().extension() == ".yaml") out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

class ExamplePanel : public ::testing::TestWithParam<std::string> {};

TEST_P(ExamplePanel, PassesCheck) {
  const std::string path = std::string(PB_SOURCE_DIR) + "/config/examples/" + GetParam();
  auto r = test::run_panelbridge({"check", path});
  EXPECT_EQ(r.exit, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out.rfind(path + ": ok (panel ", 0), 0u) << r.out;
}

// Examples are copied out of the source tree (/usr/share/panelbridge/examples): they may name
// files beside them, never anything outside their folder.
TEST_P(ExamplePanel, ReferencesNothingOutsideItsFolder) {
  std::istringstream text(test::slurp(fs::path(PB_SOURCE_DIR) / "config" / "examples" / GetParam()));
  std::string line;
  for (int n = 1; std::getline(text, line); ++n) {
    EXPECT_EQ(line.find("../shared"), std::string::npos) << "line " << n << ": " << line;
    const bool names_a_file = line.find("obj:") != std::string::npos || line.find("replay:") != std::string::npos;
    if (names_a_file) {
      EXPECT_EQ(line.find("../"), std::string::npos) << "line " << n << ": " << line;
    }
  }
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string s = fs::path(info.param).stem().string();
  for (auto& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Examples, ExamplePanel, ::testing::ValuesIn(example_panels()), test_name);

TEST(Examples, TheIssueSampleAndTheInputKindsAreThere) {
  const auto names = example_panels();
  for (const char* n : {"c172-throttle.yaml", "switch-panel.yaml", "six-pack.yaml", "demo.yaml"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

}  // namespace
}  // namespace pb::config
