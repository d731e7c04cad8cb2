// The odd files a user names by mistake: each gets its own one-line message at FILE (no line),
// with the system's reason where the system has one; nothing is parsed.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "config/text_file.hpp"
#include "panel_text.hpp"

namespace pb::config {
namespace {

namespace fs = std::filesystem;
using test::Lines;

class PanelFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pb_panel_file_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& bytes) {
    const auto p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
  static Lines load(const std::string& path) {
    Diagnostics d;
    EXPECT_FALSE(load_panel(path, d));
    return test::lines_of(d);
  }
  fs::path dir_;
};

TEST_F(PanelFile, Directory) {
  EXPECT_EQ(load(dir_.string()), Lines{dir_.string() + ": error: is a directory, not a panel file (name a file in it)"});
}

TEST_F(PanelFile, Missing) {
  const auto p = (dir_ / "nothere.yaml").string();
  EXPECT_EQ(load(p), Lines{p + ": error: cannot open the panel file: No such file or directory"});
}

TEST_F(PanelFile, UnreadableGivesTheSystemsReason) {
  const auto p = write("secret.yaml", "panel: x\ndevices: {}\n");
  ::chmod(p.c_str(), 0600);
  // root reads any file: the check runs as nobody, in a child process.
  int pipefd[2];
  ASSERT_EQ(::pipe(pipefd), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(pipefd[0]);
    if (::geteuid() == 0) {
      ::chmod(dir_.c_str(), 0755);
      if (::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(3);
    } else {
      ::chmod(p.c_str(), 0);
    }
    Diagnostics d;
    load_panel(p, d);
    const std::string out = d.format();
    (void)!::write(pipefd[1], out.data(), out.size());
    ::_exit(0);
  }
  ::close(pipefd[1]);
  std::string out;
  char buf[512];
  for (ssize_t n; (n = ::read(pipefd[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  ::close(pipefd[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "could not drop privileges";
  EXPECT_EQ(out, p + ": error: cannot open the panel file: Permission denied\n");
}

TEST_F(PanelFile, Empty) {
  const auto p = write("empty.yaml", "");
  EXPECT_EQ(load(p), Lines{p + ": error: the panel file is empty (0 bytes)"});
}

TEST_F(PanelFile, BinaryNamesTheOffsetOfTheFirstNul) {
  const auto p = write("image.yaml", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16));
  EXPECT_EQ(load(p), Lines{p + ": error: the panel file is binary, not text (a NUL byte at offset 8)"});
}

TEST_F(PanelFile, OverTheSizeLimit) {
  const auto p = write("huge.yaml", "panel: x\n" + std::string(kMaxPanelFileBytes, '#'));
  EXPECT_EQ(load(p), Lines{p + ": error: the panel file is 4.0 MiB (4194313 bytes), over the 4 MiB limit for a panel "
                               "file (is it the right file?)"});
}

TEST_F(PanelFile, NotARegularFile) {
  EXPECT_EQ(load("/dev/null"), Lines{"/dev/null: error: is a character device, not a panel file"});
}

TEST_F(PanelFile, AtTheLimitIsRead) {
  const auto p = write("big.yaml", "panel: x\ndevices: { d: { driver: sim } }\n#" +
                                       std::string(kMaxPanelFileBytes - 42, 'x'));
  ASSERT_EQ(fs::file_size(p), kMaxPanelFileBytes);
  Diagnostics d;
  EXPECT_TRUE(load_panel(p, d)) << d.format();
}

}  // namespace
}  // namespace pb::config
