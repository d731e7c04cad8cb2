// The logger off systemd: one "<priority>[panel] message" line per call on stderr, filtered by
// the minimum priority; journal detection follows JOURNAL_STREAM's dev:ino rule.
#include "daemon/log.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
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

TEST_F(CapturedStderr, ErrorLineHasSyslogPrefix3) {
  log::error("device hidraw3 gone");
  EXPECT_EQ(captured(), "<3>device hidraw3 gone\n");
}

TEST_F(CapturedStderr, EachLevelUsesItsSyslogNumber) {
  log::set_min_priority(log::Priority::debug);
  log::warning("w");
  log::notice("n");
  log::info("i");
  log::debug("d");
  log::write(log::Priority::crit, "c");
  EXPECT_EQ(captured(), "<4>w\n<5>n\n<6>i\n<7>d\n<2>c\n");
}

TEST_F(CapturedStderr, PanelBecomesBracketedPrefix) {
  log::set_panel("overhead");
  log::info("link up");
  EXPECT_EQ(captured(), "<6>[overhead] link up\n");
}

TEST_F(CapturedStderr, DefaultMinimumIsInfoSoDebugIsDropped) {
  EXPECT_EQ(log::min_priority(), log::Priority::info);
  log::debug("hidden");
  log::info("shown");
  EXPECT_EQ(captured(), "<6>shown\n");
}

TEST_F(CapturedStderr, SetMinPriorityDropsLessSevere) {
  log::set_min_priority(log::Priority::warning);
  log::notice("hidden");
  log::warning("shown");
  log::error("also shown");
  EXPECT_EQ(captured(), "<4>shown\n<3>also shown\n");
}

TEST_F(CapturedStderr, PbLogLevelNameSetsMinimum) {
  setenv("PB_LOG_LEVEL", "debug", 1);
  log::reinit_from_environment();
  log::debug("verbose");
  EXPECT_EQ(captured(), "<7>verbose\n");
}

TEST_F(CapturedStderr, PbLogLevelNumberSetsMinimum) {
  setenv("PB_LOG_LEVEL", "3", 1);
  log::reinit_from_environment();
  log::warning("hidden");
  log::error("shown");
  EXPECT_EQ(captured(), "<3>shown\n");
}

TEST_F(CapturedStderr, InvalidPbLogLevelKeepsInfo) {
  setenv("PB_LOG_LEVEL", "loud", 1);
  log::reinit_from_environment();
  EXPECT_EQ(log::min_priority(), log::Priority::info);
}

TEST_F(CapturedStderr, NewlinesInMessageStayOnOneLine) {
  log::error("first\nsecond\r\nthird");
  EXPECT_EQ(captured(), "<3>first second  third\n");
}

TEST_F(CapturedStderr, JournalStreamOfAnotherFileMeansStderr) {
  // A unit's stderr redirected to a file inherits JOURNAL_STREAM but not the inode.
  setenv("JOURNAL_STREAM", "1:1", 1);
  log::reinit_from_environment();
  EXPECT_FALSE(log::stderr_is_journal_stream());
  EXPECT_FALSE(log::journal_active());
  log::error("plain");
  EXPECT_EQ(captured(), "<3>plain\n");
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
  EXPECT_EQ(captured(), "<3>kept\n");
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
  for (int t = 0; t < kThreads; ++t) allowed.insert("<6>" + std::to_string(t) + payload);
  while (std::getline(lines, line)) {
    ++count;
    ASSERT_TRUE(allowed.count(line)) << "torn line: " << line.substr(0, 40);
  }
  EXPECT_EQ(count, kThreads * kLines);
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
