// The logger off systemd: one "[panel] level: message" line per call on stderr (colour on a
// terminal), filtered by the minimum priority; "<priority>" prefixes only when stderr is the
// journal stream (JOURNAL_STREAM's dev:ino rule) and journald's socket is missing.
#include "daemon/service/log.hpp"

#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace log = pb::log;

// Points fd 2 at a temp file for one test and gives back what was written.
class CapturedStderr : public ::testing::Test {
 protected:
  void SetUp() override {
    char name[] = "/tmp/pb-log-XXXXXX";
    file_fd_ = mkstemp(name);
    ASSERT_GE(file_fd_, 0);
    path_ = name;
    saved_fd_ = dup(STDERR_FILENO);
    ASSERT_GE(saved_fd_, 0);
    ASSERT_EQ(dup2(file_fd_, STDERR_FILENO), STDERR_FILENO);
    unsetenv("JOURNAL_STREAM");
    unsetenv("PB_LOG_LEVEL");
    unsetenv("NO_COLOR");
    log::reinit_from_environment();
    log::set_panel("");
  }
  void TearDown() override {
    dup2(saved_fd_, STDERR_FILENO);
    close(saved_fd_);
    close(file_fd_);
    std::remove(path_.c_str());
    unsetenv("JOURNAL_STREAM");
    unsetenv("PB_LOG_LEVEL");
    log::set_panel("");
    log::reinit_from_environment();
  }
  std::string captured() const {
    std::ifstream in(path_);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  std::string stderr_dev_ino() const {
    struct stat st {};
    fstat(STDERR_FILENO, &st);
    return std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
  }

  std::string path_;
  int file_fd_ = -1, saved_fd_ = -1;
};

TEST_F(CapturedStderr, ErrorLineSaysErrorWithoutSyslogPrefix) {
  log::error("device hidraw3 gone");
  EXPECT_EQ(captured(), "error: device hidraw3 gone\n");
}

TEST_F(CapturedStderr, WarningsAndWorseSayTheirLevelTheRestNothing) {
  log::set_min_priority(log::Priority::debug);
  log::warning("w");
  log::notice("n");
  log::info("i");
  log::debug("d");
  log::write(log::Priority::crit, "c");
  EXPECT_EQ(captured(), "warning: w\nn\ni\nd\ncritical: c\n");
}

TEST_F(CapturedStderr, PanelBecomesBracketedPrefix) {
  log::set_panel("overhead");
  log::info("link up");
  log::warning("slow");
  EXPECT_EQ(captured(), "[overhead] link up\n[overhead] warning: slow\n");
}

TEST_F(CapturedStderr, AFileGetsNoColour) {
  log::reinit_from_environment();
  EXPECT_FALSE(log::colour_active());
  log::error("plain");
  EXPECT_EQ(captured().find('\x1b'), std::string::npos) << captured();
}

TEST_F(CapturedStderr, SinkTakesTheLinesInsteadOfStderr) {
  std::vector<std::string> got;
  log::set_panel("demo");
  log::set_sink([&](log::Priority, const std::string& line) { got.push_back(line); });
  log::warning("X-Plane link: waiting");
  log::set_sink({});
  log::info("back on stderr");
  EXPECT_EQ(got, std::vector<std::string>{"[demo] warning: X-Plane link: waiting"});
  EXPECT_EQ(captured(), "[demo] back on stderr\n");
}

TEST_F(CapturedStderr, DefaultMinimumIsInfoSoDebugIsDropped) {
  EXPECT_EQ(log::min_priority(), log::Priority::info);
  log::debug("hidden");
  log::info("shown");
  EXPECT_EQ(captured(), "shown\n");
}

TEST_F(CapturedStderr, SetMinPriorityDropsLessSevere) {
  log::set_min_priority(log::Priority::warning);
  log::notice("hidden");
  log::warning("shown");
  log::error("also shown");
  EXPECT_EQ(captured(), "warning: shown\nerror: also shown\n");
}

TEST_F(CapturedStderr, PbLogLevelNameSetsMinimum) {
  setenv("PB_LOG_LEVEL", "debug", 1);
  log::reinit_from_environment();
  log::debug("verbose");
  EXPECT_EQ(captured(), "verbose\n");
}

TEST_F(CapturedStderr, PbLogLevelNumberSetsMinimum) {
  setenv("PB_LOG_LEVEL", "3", 1);
  log::reinit_from_environment();
  log::warning("hidden");
  log::error("shown");
  EXPECT_EQ(captured(), "error: shown\n");
}

TEST_F(CapturedStderr, InvalidPbLogLevelKeepsInfo) {
  setenv("PB_LOG_LEVEL", "loud", 1);
  log::reinit_from_environment();
  EXPECT_EQ(log::min_priority(), log::Priority::info);
}

TEST_F(CapturedStderr, NewlinesInMessageStayOnOneLine) {
  log::error("first\nsecond\r\nthird");
  EXPECT_EQ(captured(), "error: first second  third\n");
}

TEST_F(CapturedStderr, JournalStreamOfAnotherFileMeansStderr) {
  // A unit's stderr redirected to a file inherits JOURNAL_STREAM but not the inode.
  setenv("JOURNAL_STREAM", "1:1", 1);
  log::reinit_from_environment();
  EXPECT_FALSE(log::stderr_is_journal_stream());
  EXPECT_FALSE(log::journal_active());
  log::error("plain");
  EXPECT_EQ(captured(), "error: plain\n");
}

TEST_F(CapturedStderr, JournalStreamMatchingStderrIsRecognised) {
  setenv("JOURNAL_STREAM", stderr_dev_ino().c_str(), 1);
  EXPECT_TRUE(log::stderr_is_journal_stream());
}

TEST_F(CapturedStderr, JournalStreamUnsetIsNotTheJournal) {
  EXPECT_FALSE(log::stderr_is_journal_stream());
  EXPECT_FALSE(log::journal_active());
}

TEST_F(CapturedStderr, UnreachableJournalFallsBackToStderr) {
  if (access("/run/systemd/journal/socket", F_OK) == 0)
    GTEST_SKIP() << "journald is running here: the line would rightly go to it";
  setenv("JOURNAL_STREAM", stderr_dev_ino().c_str(), 1);
  log::reinit_from_environment();
  EXPECT_FALSE(log::journal_active());
  log::error("kept");
  log::set_panel("overhead");
  log::info("info");
  // journald parses "<N>" off its stream: the priority survives, and no colour or level word.
  EXPECT_EQ(captured(), "<3>kept\n<6>[overhead] info\n");
}

TEST_F(CapturedStderr, ConcurrentWritersNeverSplitALine) {
  constexpr int kThreads = 4, kLines = 200;
  const std::string payload(300, 'x');
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < kLines; ++i) log::info(std::to_string(t) + payload);
    });
  for (auto& th : threads) th.join();
  std::istringstream lines(captured());
  std::string line;
  int count = 0;
  std::set<std::string> allowed;
  for (int t = 0; t < kThreads; ++t) allowed.insert(std::to_string(t) + payload);
  while (std::getline(lines, line)) {
    ++count;
    ASSERT_TRUE(allowed.count(line)) << "torn line: " << line.substr(0, 40);
  }
  EXPECT_EQ(count, kThreads * kLines);
}

// stderr on a real terminal (a pty): colour for the level word, unless NO_COLOR or TERM=dumb.
class TerminalStderr : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(openpty(&master_, &slave_, nullptr, nullptr, nullptr), 0);
    termios t{};
    tcgetattr(slave_, &t);
    cfmakeraw(&t);  // no \n -> \r\n translation: the bytes as written
    tcsetattr(slave_, TCSANOW, &t);
    saved_ = dup(STDERR_FILENO);
    ASSERT_EQ(dup2(slave_, STDERR_FILENO), STDERR_FILENO);
    unsetenv("JOURNAL_STREAM");
    unsetenv("NO_COLOR");
    setenv("TERM", "xterm", 1);
    log::set_panel("");
  }
  void TearDown() override {
    dup2(saved_, STDERR_FILENO);
    close(saved_);
    close(slave_);
    close(master_);
    unsetenv("NO_COLOR");
    log::reinit_from_environment();
  }
  std::string read_back() {
    std::string out;
    char buf[512];
    pollfd p{master_, POLLIN, 0};
    while (poll(&p, 1, 100) == 1) {
      const ssize_t n = read(master_, buf, sizeof buf);
      if (n <= 0) break;
      out.append(buf, static_cast<std::size_t>(n));
    }
    return out;
  }
  int master_ = -1, slave_ = -1, saved_ = -1;
};

TEST_F(TerminalStderr, ErrorsRedWarningsMagentaInfoPlain) {
  log::reinit_from_environment();
  EXPECT_TRUE(log::colour_active());
  log::error("e");
  log::warning("w");
  log::info("i");
  EXPECT_EQ(read_back(), "\x1b[1;31merror:\x1b[0m e\n\x1b[1;35mwarning:\x1b[0m w\ni\n");
}

TEST_F(TerminalStderr, NoColorTurnsColourOff) {
  setenv("NO_COLOR", "1", 1);
  log::reinit_from_environment();
  EXPECT_FALSE(log::colour_active());
  log::error("e");
  EXPECT_EQ(read_back(), "error: e\n");
}

TEST_F(TerminalStderr, EmptyNoColorKeepsColour) {
  setenv("NO_COLOR", "", 1);
  log::reinit_from_environment();
  EXPECT_TRUE(log::colour_active());
}

TEST_F(TerminalStderr, DumbTerminalGetsNoColour) {
  setenv("TERM", "dumb", 1);
  log::reinit_from_environment();
  EXPECT_FALSE(log::colour_active());
}

TEST(ParsePriority, AcceptsNamesAndNumbersOnly) {
  log::Priority p = log::Priority::info;
  EXPECT_TRUE(log::parse_priority("warning", p));
  EXPECT_EQ(p, log::Priority::warning);
  EXPECT_TRUE(log::parse_priority("0", p));
  EXPECT_EQ(p, log::Priority::emerg);
  EXPECT_FALSE(log::parse_priority("8", p));
  EXPECT_FALSE(log::parse_priority("3x", p));
  EXPECT_FALSE(log::parse_priority("", p));
  EXPECT_EQ(p, log::Priority::emerg);
}

}  // namespace
