// The per-panel limits (config/panel_limits.hpp) and the OBJ8 limits the loader applies
// (config/limits.hpp): each refused at FILE:LINE:COL naming the limit and what to change.
#include "config/panel_limits.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "panel_text.hpp"

namespace pb::config {
namespace {

using test::kDevices;
using test::Lines;
using test::load_lines;

std::string many(const char* section, std::size_t n, const std::function<std::string(std::size_t)>& item) {
  std::string s = std::string(kDevices) + section + ":\n";
  for (std::size_t i = 0; i < n; ++i) s += item(i);
  return s;
}

TEST(PanelLimits, AnInputPastTheLimitIsNamedWithTheLimit) {
  const auto text = many("inputs", kMaxInputs + 1, [](std::size_t i) {
    return "  - { from: quadrant/axis." + std::to_string(i) + ", to: sim/a" + std::to_string(i) + " }\n";
  });
  // Inputs start at line 10; input 2049 stands on line 10 + 2048.
  EXPECT_EQ(load_lines(text),
            Lines{"p.yaml:2058:5: error: inputs: this is input 2049 of 2049, past the limit of 2048 inputs per panel; "
                  "split the panel into two files, one systemd instance each (panelbridge@NAME)"});
  bool ok = false;
  EXPECT_TRUE(load_lines(many("inputs", kMaxInputs, [](std::size_t i) {
                           return "  - { from: quadrant/axis." + std::to_string(i) + ", to: sim/a" + std::to_string(i) + " }\n";
                         }), &ok).empty());
  EXPECT_TRUE(ok);
}

TEST(PanelLimits, AnOutputPastTheLimitIsNamedWithTheLimit) {
  const auto text = many("outputs", kMaxOutputs + 1, [](std::size_t i) {
    return "  - { from: sim/o" + std::to_string(i) + ", to: gauges/servo." + std::to_string(i) + " }\n";
  });
  EXPECT_EQ(load_lines(text),
            Lines{"p.yaml:2058:5: error: outputs: this is output 2049 of 2049 (text outputs included), past the limit "
                  "of 2048 outputs per panel; split the panel into two files, one systemd instance each "
                  "(panelbridge@NAME)"});
}

// A panel within the limits, checked against smaller ones: the channel and dataref counts.
PanelConfig small_panel() {
  Diagnostics d;
  auto cfg = load_panel_text(std::string(kDevices) +
                                 "inputs:\n"
                                 "  - { from: quadrant/axis.Z, to: sim/a }\n"    // 10
                                 "  - { from: quadrant/button.3, to: sim/b }\n"  // 11
                                 "outputs:\n"
                                 "  - { from: sim/a, to: gauges/servo.0 }\n"     // 13
                                 "  - { from: sim/c, to: gauges/servo.1 }\n",    // 14
                             "p.yaml", d);
  EXPECT_TRUE(cfg) << (d.empty() ? "" : d.items().front().format());
  return cfg ? *cfg : PanelConfig{};
}

TEST(PanelLimits, TheFirstChannelPastTheLimitIsNamed) {
  const auto cfg = small_panel();
  Diagnostics d;
  check_panel_limits(cfg, d, {.max_channels = 3});
  EXPECT_EQ(test::lines_of(d),
            Lines{"p.yaml:14:24: error: channel gauges/servo.1 is device channel number 4 of the panel, past the limit "
                  "of 3 channels per panel; split the panel into two files, one systemd instance each "
                  "(panelbridge@NAME)"});
  d.clear();
  check_panel_limits(cfg, d, {.max_channels = 4});
  EXPECT_TRUE(d.empty());
}

TEST(PanelLimits, TheFirstDatarefPastTheLimitIsNamedWhereItIsUsed) {
  const auto cfg = small_panel();
  Diagnostics d;
  check_panel_limits(cfg, d, {.max_datarefs = 2});  // sim/a, sim/b, then sim/c
  EXPECT_EQ(test::lines_of(d),
            Lines{"p.yaml:14:13: error: dataref sim/c is the panel's dataref number 3 (of 3, those of its .obj files "
                  "included), past the limit of 2 datarefs per panel; split the panel into two files, one systemd "
                  "instance each (panelbridge@NAME)"});
}

struct TempDir {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("pb-limits-" + std::to_string(getpid()));
  TempDir() { std::filesystem::create_directories(dir); }
  ~TempDir() { std::filesystem::remove_all(dir); }
};

TEST(PanelLimits, AnObjFileWithTooManyAnimationCommandsIsRefusedAtThePastOne) {
  TempDir t;
  {
    std::ofstream obj(t.dir / "big.obj");
    obj << "I\n800\nOBJ\n\nANIM_begin\n";  // lines 1..5
    for (std::size_t i = 0; i <= kMaxObjCommands; ++i) obj << "ANIM_rotate 0 0 1 0 90 0 1 sim/x\n";
    obj << "ANIM_end\n";
  }
  Diagnostics d;
  EXPECT_FALSE(load_panel_text(std::string(kDevices) + "animations:\n  g: { obj: big.obj }\n",
                               (t.dir / "p.yaml").string(), d));
  EXPECT_EQ(test::lines_of(d),
            Lines{(t.dir / "big.obj").string() +
                  ":50006:1: error: animation command number 50001, past the limit of 50000 animation commands in "
                  "one OBJ8 file (a whole cockpit has a few thousand); name a smaller .obj, or an anim: snippet of "
                  "the blocks the panel drives"});
}

TEST(PanelLimits, AnObjFilePastTheSizeLimitIsRefusedBeforeItIsRead) {
  TempDir t;
  { std::ofstream(t.dir / "huge.obj") << "I\n800\nOBJ\n"; }
  std::filesystem::resize_file(t.dir / "huge.obj", kMaxObjFileBytes + 1);  // sparse: no disk used
  Diagnostics d;
  EXPECT_FALSE(load_panel_text(std::string(kDevices) + "animations:\n  g: { obj: huge.obj }\n",
                               (t.dir / "p.yaml").string(), d));
  EXPECT_EQ(test::lines_of(d),
            Lines{(t.dir / "p.yaml").string() + ":10:13: error: animations.g.obj: " + (t.dir / "huge.obj").string() +
                  ": the .obj file is 256.0 MiB (268435457 bytes), over the 256 MiB limit for a .obj file (is it the "
                  "right file?) (paths are relative to the panel file)"});
}

}  // namespace
}  // namespace pb::config
