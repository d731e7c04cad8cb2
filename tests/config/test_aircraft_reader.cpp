// The aircraft: section (issue 24): ICAO: { NAME: animation entry }, each NAME one of
// animations:, every OBJ read and checked at load; what is not valid says where and what is.
#include <gtest/gtest.h>

#include "panel_text.hpp"

namespace pb::config {
namespace {

using test::Lines;

const std::string kAnimations =
    "animations:\n"                                                                            // 9
    "  asi: { anim: \"ANIM_begin\\nANIM_rotate 0 0 -1 0 300 0 200 sim/asi\\nANIM_end\" }\n"      // 10
    "  rpm: { anim: \"ANIM_begin\\nANIM_rotate 0 0 -1 0 300 0 3000 sim/rpm\\nANIM_end\" }\n"     // 11
    "aircraft:\n";                                                                             // 12

std::string panel(const std::string& aircraft) { return std::string(test::kDevices) + kAnimations + aircraft; }

TEST(AircraftReader, EachAircraftReplacesNamedAnimations) {
  Diagnostics d;
  const auto cfg = test::loaded(panel("  SR22:\n"
      "    asi: { anim: \"ANIM_begin\\nANIM_rotate 0 0 -1 0 300 0 400 sim/asi_sr22\\nANIM_end\" }\n"
      "  B738:\n"
      "    asi: { anim: \"ANIM_begin\\nANIM_rotate 0 0 -1 0 300 0 500 sim/asi\\nANIM_end\" }\n"
      "    rpm: { anim: \"ANIM_begin\\nANIM_rotate 0 0 -1 0 300 0 100 sim/n1\\nANIM_end\" }\n"), d);
  ASSERT_EQ(cfg.aircraft.size(), 2u);
  EXPECT_EQ(cfg.aircraft[0].icao, "SR22");
  EXPECT_EQ(cfg.aircraft[0].pos.line, 13);
  ASSERT_EQ(cfg.aircraft[0].animations.size(), 1u);
  EXPECT_EQ(cfg.aircraft[0].animations[0].name, "asi");
  ASSERT_TRUE(cfg.aircraft[0].animations[0].model);
  EXPECT_EQ(cfg.aircraft[1].animations.size(), 2u);
  EXPECT_TRUE(cfg.datarefs->find("sim/asi_sr22")) << "an aircraft's datarefs are the panel's too (subscribed)";
  EXPECT_EQ(cfg.animations.size(), 2u) << "the defaults stay";
}

TEST(AircraftReader, WhatIsNotValidSaysWhereAndWhatIs) {
  EXPECT_EQ(test::load_lines(panel("  SR22:\n    airspeed: { anim: \"ANIM_begin\\nANIM_end\" }\n")),
            Lines{"p.yaml:14:5: error: aircraft.SR22: no animation named 'airspeed' to replace; an aircraft's entry "
                  "replaces one of animations: (asi, rpm)"});
  EXPECT_EQ(test::load_lines(panel("  SR22: sr22.obj\n")),
            Lines{"p.yaml:13:3: error: aircraft.SR22: expected the animations this aircraft changes, NAME: { obj: FILE, "
                  "block: {...} } (or { anim: SNIPPET }), NAME one of animations: (asi, rpm)"});
  EXPECT_EQ(test::load_lines(panel("  SR22:\n    asi: { obj: nothere.obj }\n")),
            Lines{"p.yaml:14:17: error: aircraft.SR22.asi.obj: nothere.obj: cannot open the .obj file: No such file or "
                  "directory (paths are relative to the panel file)"});
  EXPECT_EQ(test::load_lines(panel("  SR22:\n    asi: { anim: \"ANIM_begin\\nANIM_rotate 0 0 -1 0 300 0 x sim/asi\\nANIM_end\" }\n"))
                .size(),
            1u)
      << "an OBJ8 error in an aircraft's snippet is found at load";
  EXPECT_EQ(test::load_lines(std::string(test::kDevices) + "aircraft: [SR22]\n"),
            Lines{"p.yaml:9:11: error: aircraft: expected a mapping of ICAO: { NAME: { obj: FILE, block: {...} } }, ICAO "
                  "as X-Plane's acf_ICAO says it (C172, SR22, B738)"});
}

}  // namespace
}  // namespace pb::config
