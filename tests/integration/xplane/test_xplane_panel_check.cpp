// `panelbridge check` (and `run`) report mistakes in `sim: { xplane: ... }` at FILE:LINE:COL.
#include "support/child_process.hpp"
#include "xplane_panel_fixture.hpp"

namespace pb::test::xp {
namespace {

// "FILE:LINE:COL" of the first `needle` at or after line `line` (1-based) of `text`.
std::string where(const fs::path& file, const std::string& text, int line, const std::string& needle) {
  std::size_t start = 0;
  for (int i = 1; i < line; ++i) start = text.find('\n', start) + 1;
  const auto end = text.find('\n', start);
  const auto col = text.substr(start, end - start).find(needle);
  EXPECT_NE(col, std::string::npos) << needle;
  return file.string() + ":" + std::to_string(line) + ":" + std::to_string(col + 1);
}

TEST(XPlanePanelCheck, ValidSimSectionIsOk) {
  Workdir w;
  auto cfg = w.write("p.yaml", panel_yaml(49000));
  ChildProcess p({panelbridge_binary(), "check", cfg.string()});
  EXPECT_EQ(p.wait(), 0) << p.err();
  EXPECT_NE(p.out().find(": ok"), std::string::npos) << p.out();
}

TEST(XPlanePanelCheck, EachBadKeyIsReportedAtItsFileLineColumn) {
  Workdir w;
  std::string yaml = panel_yaml(49000);
  const std::string good = "  xplane: { host: 127.0.0.1, port: 49000, rate_hz: 30, stale_after: 1 }\n";
  const std::string bad = "  xplane:\n"
                          "    host: 300.1.2.3\n"
                          "    port: 70000\n"
                          "    rate_hz: fast\n"
                          "    stale_afterr: 1\n";
  ASSERT_NE(yaml.find(good), std::string::npos);
  yaml.replace(yaml.find(good), good.size(), bad);
  auto cfg = w.write("p.yaml", yaml);
  ChildProcess p({panelbridge_binary(), "check", cfg.string()});
  EXPECT_EQ(p.wait(), 2);
  const auto err = p.err();
  EXPECT_NE(err.find(where(cfg, yaml, 4, "300.1.2.3") + ": error: sim.xplane.host: '300.1.2.3' is not an IPv4 address"),
            std::string::npos) << err;
  EXPECT_NE(err.find(where(cfg, yaml, 5, "70000") + ": error: sim.xplane.port"), std::string::npos) << err;
  EXPECT_NE(err.find(where(cfg, yaml, 6, "fast") + ": error: sim.xplane.rate_hz"), std::string::npos) << err;
  EXPECT_NE(err.find(where(cfg, yaml, 7, "stale_afterr") + ": error: sim.xplane"), std::string::npos) << err;
  EXPECT_NE(err.find("stale_afterr"), std::string::npos) << err;
  EXPECT_NE(err.find(cfg.string() + ": invalid (4 errors)"), std::string::npos) << err;
}

TEST(XPlanePanelCheck, RunRefusesAnInvalidSimSectionWithExitTwo) {
  Workdir w;
  std::string yaml = panel_yaml(49000);
  const std::string from = "rate_hz: 30";
  yaml.replace(yaml.find(from), from.size(), "rate_hz: 500");
  auto cfg = w.write("p.yaml", yaml);
  ChildProcess p({panelbridge_binary(), "run", "--config", cfg.string(), "--duration", "1"});
  EXPECT_EQ(p.wait(), 2);
  EXPECT_NE(p.err().find(where(cfg, yaml, 3, "500") + ": error: sim.xplane.rate_hz"), std::string::npos) << p.err();
}

}  // namespace
}  // namespace pb::test::xp
