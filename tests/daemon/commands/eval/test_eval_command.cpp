// Runs the real executable: `panelbridge eval [--set N=V]... [--values F] [--json] FILE|-`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/test_dir.hpp"

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class EvalCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = pb::test::test_dir_path("pb_eval_test", "_");
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

  // args are passed through the shell in single quotes; none of them contains one.
  Outcome run(const std::vector<std::string>& args, const std::string& stdin_text = "") {
    std::string cmd = std::string("'") + PB_PANELBRIDGE + "' eval";
    for (const auto& a : args) cmd += " '" + a + "'";
    fs::path in = write("stdin.txt", stdin_text);
    cmd += " <'" + in.string() + "' >'" + (dir_ / "out.txt").string() + "' 2>'" + (dir_ / "err.txt").string() + "'";
    int status = std::system(cmd.c_str());
    Outcome r;
    r.exit = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(dir_ / "out.txt");
    r.err = slurp(dir_ / "err.txt");
    return r;
  }

  fs::path dir_;
};

const char* kFile =
    "I\n800\nOBJ\n"
    "ANIM_begin\n"                                     // 4
    "  ANIM_trans 0 0 0 2 0 0 0 1 sim/x\n"             // 5
    "  ANIM_rotate 0 0 2 0 90 0 1 sim/a[1]\n"          // 6
    "  ANIM_begin\n"                                   // 7
    "    ANIM_hide 0 1 sim/h\n"                        // 8
    "  ANIM_end\n"
    "ANIM_end\n";

TEST_F(EvalCommand, JsonHasTheDocumentedShape) {
  auto f = write("a.obj", kFile);
  Outcome r = run({"--json", "--set", "sim/x=0.5", "--set", "sim/a[1]=1", "--set", "sim/h=0.5", f.string()});
  ASSERT_EQ(r.exit, 0) << r.err;
  EXPECT_EQ(r.err, "");
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["blocks"].size(), 2u);
  const auto& b0 = j["blocks"][0];
  EXPECT_EQ(b0["line"], 4);
  EXPECT_TRUE(b0["parent"].is_null());
  EXPECT_EQ(b0["visible"], true);
  // R8: translate (1,0,0), then rotate 90 about +Z: origin (1,0,0), X axis -> +Y
  EXPECT_NEAR(b0["matrix"][0][3].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(b0["matrix"][1][0].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(b0["matrix"][0][1].get<double>(), -1.0, 1e-9);
  EXPECT_EQ(b0["matrix"][3], nlohmann::json::parse("[0.0,0.0,0.0,1.0]"));
  const auto& c0 = b0["commands"][0];
  EXPECT_EQ(c0["line"], 5);
  EXPECT_EQ(c0["kind"], "translate");
  EXPECT_EQ(c0["dataref"], "sim/x");
  EXPECT_FALSE(c0.contains("axis"));
  EXPECT_EQ(c0["value"], nlohmann::json::parse("[1.0,0.0,0.0]"));
  const auto& c1 = b0["commands"][1];
  EXPECT_EQ(c1["kind"], "rotate");
  EXPECT_EQ(c1["axis"], nlohmann::json::parse("[0.0,0.0,1.0]"));  // normalised
  EXPECT_NEAR(c1["value"].get<double>(), 90.0, 1e-9);
  const auto& b1 = j["blocks"][1];
  EXPECT_EQ(b1["parent"], 0);
  EXPECT_EQ(b1["visible"], false);
  EXPECT_EQ(b1["commands"][0]["kind"], "hide");
  EXPECT_EQ(b1["commands"][0]["value"], true);
  // key order as documented
  EXPECT_EQ(r.out.rfind("{\"blocks\":[{\"line\":4,\"parent\":null,\"visible\":true,\"matrix\":[[", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("{\"line\":6,\"kind\":\"rotate\",\"dataref\":\"sim/a[1]\",\"axis\":["), std::string::npos) << r.out;
}

TEST_F(EvalCommand, TableIsTheDefault) {
  auto f = write("a.obj", kFile);
  Outcome r = run({"--set", "sim/a[1]=2", "--set", "sim/x=0", "--set", "sim/h=5", f.string()});
  ASSERT_EQ(r.exit, 0) << r.err;
  EXPECT_NE(r.out.find("block"), std::string::npos);
  EXPECT_NE(r.out.find("180 about (0 0 1)"), std::string::npos) << r.out;
}

// The table starts with the block list every block list shows (errors of `check` too): name,
// line, datarefs read, moving axes with their ranges and key ranges.
TEST_F(EvalCommand, TableStartsWithTheBlockList) {
  auto f = write("named.obj", "I\n800\nOBJ\n# 1 Empty: Speed Needle\n" + std::string(kFile).substr(10));
  Outcome r = run({"--set", "sim/a[1]=1", "--set", "sim/x=0", "--set", "sim/h=0", f.string()});
  ASSERT_EQ(r.exit, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find("\n\n") + 2),
            "2 blocks:\n"
            "  line 5 \"Speed Needle\": reads sim/x, sim/a[1]; rotation about [0, 0, 1]: 0 to 90 degrees over keys 0 "
            "to 1; translation along [1, 0, 0]: 0 to 2 metres over keys 0 to 1\n"
            "  line 8: reads sim/h; rotation about [0, 0, 1]: 0 to 90 degrees over keys 0 to 1; translation along [1, 0, "
            "0]: 0 to 2 metres over keys 0 to 1; shown or hidden\n\n");
  Outcome j = run({"--json", f.string()});
  ASSERT_EQ(j.exit, 0) << j.err;
  const auto json = nlohmann::json::parse(j.out);
  EXPECT_EQ(json["blocks"][0]["name"], "Speed Needle");
  EXPECT_EQ(json["blocks"][1]["name"], "");
}

TEST_F(EvalCommand, R5_UnprovidedDatarefsWarnOnceEachAndExitZero) {
  auto f = write("a.obj", std::string(kFile) + "ANIM_begin\nANIM_show 0 1 sim/h\nANIM_end\n");
  Outcome r = run({"--set", "sim/x=1", f.string()});
  EXPECT_EQ(r.exit, 0);
  EXPECT_NE(r.err.find(f.string() + ":6:30: warning: no --set or --values gives dataref 'sim/a[1]' a value; it reads 0"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(f.string() + ":8:19: warning: no --set or --values gives dataref 'sim/h'"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("sim/h", r.err.find("sim/h") + 1), std::string::npos) << "one warning per dataref";
}

TEST_F(EvalCommand, ValuesFileAndSetsCombineSetWins) {
  auto f = write("a.obj", kFile);
  auto v = write("v.json", R"({"sim/x": 1, "sim/a": [0, 0.5], "sim/h": 9})");
  Outcome r = run({"--json", "--values", v.string(), "--set", "sim/x=0.25", f.string()});
  ASSERT_EQ(r.exit, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["blocks"][0]["commands"][0]["value"][0].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(j["blocks"][0]["commands"][1]["value"].get<double>(), 45, 1e-9);
  EXPECT_EQ(j["blocks"][1]["visible"], true);
  EXPECT_NE(r.err.find("'sim/a[0]'; its value is not used"), std::string::npos) << r.err;
}

TEST_F(EvalCommand, StdinIsDash) {
  Outcome r = run({"--json", "--set", "t=1", "-"}, "ANIM_begin\nANIM_rotate 0 1 0 0 360 0 10 t\nANIM_end\n");
  ASSERT_EQ(r.exit, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["blocks"][0]["commands"][0]["value"].get<double>(), 36, 1e-9);
}

TEST_F(EvalCommand, ParseErrorExitsTwoWithFileLineCol) {
  auto f = write("bad.obj", "ANIM_begin\nANIM_rotate 0 1 0 1.2.3 5\nANIM_end\n");
  Outcome r = run({f.string()});
  EXPECT_EQ(r.exit, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err.rfind(f.string() + ":2:19: error: expected a number for r1", 0), 0u) << r.err;
}

TEST_F(EvalCommand, StdinParseErrorNamesDash) {
  Outcome r = run({"-"}, "ANIM_end\n");
  EXPECT_EQ(r.exit, 2);
  EXPECT_EQ(r.err, "-:1:1: error: ANIM_end with no open ANIM_begin\n");
}

TEST_F(EvalCommand, WarningsDoNotChangeTheExitCode) {
  auto f = write("w.obj", "FROB 1\nANIM_begin\nANIM_end\n");
  Outcome r = run({f.string()});
  EXPECT_EQ(r.exit, 0);
  EXPECT_NE(r.err.find(f.string() + ":1:1: warning: unknown command 'FROB'"), std::string::npos) << r.err;
}

TEST_F(EvalCommand, UnreadableFileExitsOne) {
  Outcome r = run({(dir_ / "missing.obj").string()});
  EXPECT_EQ(r.exit, 1);
  EXPECT_NE(r.err.find("cannot open"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("missing.obj"), std::string::npos) << r.err;
}

TEST_F(EvalCommand, BadSetExitsOne) {
  auto f = write("a.obj", kFile);
  Outcome no_eq = run({"--set", "sim/x", f.string()});
  EXPECT_EQ(no_eq.exit, 1);
  EXPECT_NE(no_eq.err.find("expected NAME=VALUE"), std::string::npos) << no_eq.err;
  Outcome bad_value = run({"--set", "sim/x=fast", f.string()});
  EXPECT_EQ(bad_value.exit, 1);
  EXPECT_NE(bad_value.err.find("'fast' is not a number"), std::string::npos) << bad_value.err;
  Outcome bad_name = run({"--set", "sim/x[a]=1", f.string()});
  EXPECT_EQ(bad_name.exit, 1);
  EXPECT_NE(bad_name.err.find("is not a dataref name"), std::string::npos) << bad_name.err;
}

TEST_F(EvalCommand, BadValuesFileExitsOne) {
  auto f = write("a.obj", kFile);
  Outcome r = run({"--values", write("v.json", "{nope").string(), f.string()});
  EXPECT_EQ(r.exit, 1);
  EXPECT_NE(r.err.find("not valid JSON"), std::string::npos) << r.err;
  Outcome s = run({"--values", write("w.json", R"({"sim/x": "fast"})").string(), f.string()});
  EXPECT_EQ(s.exit, 1);
  EXPECT_NE(s.err.find("\"sim/x\" has no number value"), std::string::npos) << s.err;
}

TEST_F(EvalCommand, ShippedRpmGaugeExample) {
  std::string example = std::string(PB_SOURCE_DIR) + "/config/examples/rpm_gauge.anim";
  Outcome r = run({"--json", "--set", "sim/cockpit2/engine/indicators/engine_speed_rpm[0]=2400", example});
  ASSERT_EQ(r.exit, 0) << r.err;
  EXPECT_EQ(r.err, "");
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["blocks"].size(), 1u);
  EXPECT_NEAR(j["blocks"][0]["commands"][1]["value"].get<double>(), -300.0 * 2400 / 3500, 1e-9);
}

}  // namespace
