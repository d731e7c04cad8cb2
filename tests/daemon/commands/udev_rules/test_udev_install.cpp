// `panelbridge udev-rules --install`: the per-panel rules file written atomically into a rules
// directory (a temporary one here, --rules-dir), the subsystems re-triggered, the message when
// not root; and the shipped default rules grant no hidraw node.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "config/run_panelbridge.hpp"
#include "daemon/commands/udev_rules/udev_rules.hpp"
#include "support/skip_or_fail.hpp"
#include "support/test_dir.hpp"

namespace pb::daemon {
namespace {

namespace fs = std::filesystem;
using config::test::run_panelbridge;
using config::test::slurp;

struct TempDir {
  fs::path dir = test::test_dir_path("pb-udev");
  TempDir() {
    fs::remove_all(dir);
    fs::create_directories(dir / "rules.d");
  }
  ~TempDir() { fs::remove_all(dir); }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return dir / name;
  }
};

const char* kPanel =
    "panel: yoke\ndevices:\n"
    "  y: { driver: hid, match: { vid: 0x068e, pid: 0x00f2 } }\n"
    "  pi: { driver: gpio, chip: gpiochip0, inputs: { gear: 17 } }\n";

ino_t inode_of(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 ? st.st_ino : 0;
}

// `panelbridge ARGS` as user nobody (setpriv drops root): what a non-root user sees.
config::test::Run run_as_nobody(const TempDir& t, const std::vector<std::string>& args) {
  std::string cmd = "/usr/bin/setpriv --reuid=65534 --regid=65534 --clear-groups '" + std::string(PB_PANELBRIDGE) + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " </dev/null >'" + (t.dir / "out").string() + "' 2>'" + (t.dir / "err").string() + "'";
  const int status = std::system(cmd.c_str());
  config::test::Run r;
  r.exit = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(t.dir / "out");
  r.err = slurp(t.dir / "err");
  return r;
}

std::size_t files_in(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(UdevInstall, WritesThePanelsRulesFileWithMode0644AndNoTemporaryLeft) {
  TempDir t;
  const auto cfg = t.write("yoke.yaml", kPanel);
  const auto r = run_panelbridge({"udev-rules", "--config", cfg.string(), "--install", "--rules-dir",
                                  (t.dir / "rules.d").string()});
  ASSERT_EQ(r.exit, 0) << r.err;
  const auto file = t.dir / "rules.d" / "61-panelbridge-yoke.rules";
  EXPECT_NE(r.out.find("wrote " + file.string() + "\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("udev does not read " + (t.dir / "rules.d").string() + ": not reloaded"), std::string::npos)
      << r.out;
  const auto text = slurp(file);
  EXPECT_NE(text.find("SUBSYSTEM==\"hidraw\", ATTRS{idVendor}==\"068e\", ATTRS{idProduct}==\"00f2\", "
                      "GROUP=\"panelbridge\", MODE=\"0660\"\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("SUBSYSTEM==\"gpio\", KERNEL==\"gpiochip0\", GROUP=\"panelbridge\""), std::string::npos) << text;
  struct stat st {};
  ASSERT_EQ(::stat(file.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
  EXPECT_EQ(files_in(t.dir / "rules.d"), 1u);  // no temporary file left behind
}

TEST(UdevInstall, ASecondInstallReplacesTheFileWhole) {
  TempDir t;
  const auto cfg = t.write("yoke.yaml", kPanel);
  const std::vector<std::string> args{"udev-rules", "--config", cfg.string(), "--install", "--rules-dir",
                                      (t.dir / "rules.d").string()};
  ASSERT_EQ(run_panelbridge(args).exit, 0);
  const auto file = t.dir / "rules.d" / "61-panelbridge-yoke.rules";
  const auto inode_before = inode_of(file);
  ASSERT_NE(inode_before, 0u);
  t.write("yoke.yaml", "panel: yoke\ndevices:\n  y: { driver: hid, match: { vid: 0x044f, pid: 0xb10a } }\n");
  ASSERT_EQ(run_panelbridge(args).exit, 0);
  const auto text = slurp(file);
  EXPECT_NE(text.find("ATTRS{idVendor}==\"044f\""), std::string::npos) << text;
  EXPECT_EQ(text.find("068e"), std::string::npos) << text;  // nothing of the old file
  EXPECT_EQ(text.find("gpio"), std::string::npos) << text;
  EXPECT_NE(inode_of(file), inode_before);  // a new file renamed over the old one, not rewritten in place
  EXPECT_EQ(files_in(t.dir / "rules.d"), 1u);
}

TEST(UdevInstall, WithoutRootItSaysToRunItAsRootAndWritesNothing) {
  if (::geteuid() != 0 || ::access("/usr/bin/setpriv", X_OK) != 0) PB_SKIP_LOUDLY("needs root and setpriv to drop it");
  TempDir t;
  const auto cfg = t.write("yoke.yaml", kPanel);
  fs::permissions(t.dir, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                             fs::perms::others_read | fs::perms::others_exec);
  fs::permissions(cfg, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read);
  const auto r = run_as_nobody(t, {"udev-rules", "--config", cfg.string(), "--install", "--rules-dir",
                                   (t.dir / "rules.d").string()});
  EXPECT_EQ(r.exit, 1);
  EXPECT_NE(r.err.find("panelbridge udev-rules --install: writing " + (t.dir / "rules.d").string() +
                       " and reloading udev needs root; run: sudo panelbridge udev-rules --config " + cfg.string() +
                       " --install"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(files_in(t.dir / "rules.d"), 0u);
}

TEST(UdevInstall, TriggersEachSubsystemTheRulesMatchOnce) {
  EXPECT_EQ(udev_subsystems("# device y (hid)\nSUBSYSTEM==\"hidraw\", ATTRS{idVendor}==\"068e\"\n"
                            "SUBSYSTEM==\"hidraw\", KERNEL==\"hidraw7\"\n# SUBSYSTEM==\"commented\"\n"
                            "SUBSYSTEM==\"tty\", KERNEL==\"ttyUSB0\"\n"),
            (std::vector<std::string>{"hidraw", "tty"}));
  EXPECT_TRUE(udev_subsystems("# device gauges (sim)\n# no device node (simulated)\n").empty());
}

TEST(UdevInstall, TheShippedDefaultRulesGrantNoHidrawNode) {
  std::ifstream in(std::string(PB_SOURCE_DIR) + "/systemd/60-panelbridge.rules");
  ASSERT_TRUE(in);
  std::string line;
  int rules = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    ++rules;
    EXPECT_EQ(line.find("hidraw"), std::string::npos) << "a generic hidraw grant (every keyboard): " << line;
    const bool known = line.rfind("SUBSYSTEM==\"gpio\"", 0) == 0 || line.rfind("SUBSYSTEM==\"i2c-dev\"", 0) == 0 ||
                       line.find("ATTR{idVendor}==\"1ffb\"") != std::string::npos;
    EXPECT_TRUE(known) << "a rule the defaults do not keep: " << line;
  }
  EXPECT_EQ(rules, 3);  // gpio, i2c-dev, Pololu USB
}

}  // namespace
}  // namespace pb::daemon
