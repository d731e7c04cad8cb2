// Asking serial ports for MobiFlight boards (what `devices` shows): a board's identity and
// config, nothing written to it; a port another program holds is left alone (no open, so no
// DTR reset, and no stolen bytes); a port with nothing MobiFlight behind it says so.
#include "drivers/mobiflight/board_probe.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <filesystem>
#include <thread>

#include "drivers/mobiflight/twin/board_twin.hpp"
#include "support/test_dir.hpp"

extern char** environ;

namespace pb::mobiflight {
namespace {

using namespace std::chrono_literals;

// A twin whose loop runs in its own thread while the probe runs its own.
struct TwinThread {
  boost::asio::io_context loop;
  std::unique_ptr<BoardTwin> twin;
  std::thread thread;
  explicit TwinThread(BoardTwin::Options o) {
    twin = std::make_unique<BoardTwin>(loop, std::move(o));
    thread = std::thread([this] {
      auto work = boost::asio::make_work_guard(loop);
      loop.run();
    });
  }
  void stop() {
    loop.stop();
    if (thread.joinable()) thread.join();
  }
  ~TwinThread() { stop(); }
};

struct Probe : ::testing::Test {
  std::filesystem::path dir = test::test_dir_path("pb-probe");
  Probe() { std::filesystem::create_directories(dir); }
  ~Probe() override { std::filesystem::remove_all(dir); }
  BoardTwin::Options twin(const std::string& config) {
    BoardTwin::Options o;
    o.link = (dir / "ttyACM0").string();
    o.serial = "SN-CB1-568";
    o.name = "Overhead";
    o.config = config;
    return o;
  }
  SessionTiming fast{300ms, 300ms, 60s};
};

TEST_F(Probe, ABoardSaysWhoItIsAndWhatItHoldsAndGetsNothingElse) {
  TwinThread t(twin("1.22.Btn1:3.13.Led1:"));
  auto found = probe_ports({t.twin->link(), (dir / "ttyNOPE").string()}, fast);
  ASSERT_EQ(found.size(), 2u);
  ASSERT_TRUE(found[0].info) << found[0].problem;
  EXPECT_EQ(found[0].info->serial, "SN-CB1-568");
  EXPECT_EQ(found[0].info->name, "Overhead");
  ASSERT_TRUE(found[0].config);
  EXPECT_EQ(found[0].config->text(), "1.22.Btn1:3.13.Led1:");
  EXPECT_EQ(found[1].problem, "port " + (dir / "ttyNOPE").string() + ": No such file or directory");
  t.stop();  // then its record is ours to read
  EXPECT_EQ(t.twin->received(), (std::vector<std::string>{"9", "12"}));  // no trigger, no output, no upload
}

TEST_F(Probe, APortAnotherPanelbridgeHoldsIsNotRead) {
  TwinThread t(twin("1.22.Btn1:"));
  const int fd = ::open(t.twin->link().c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);  // as the driver takes it
  std::this_thread::sleep_for(50ms);
  auto found = probe_ports({t.twin->link()}, fast);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_FALSE(found[0].info);
  EXPECT_NE(found[0].problem.find("in use by another program"), std::string::npos) << found[0].problem;
  ::close(fd);
  EXPECT_EQ(t.twin->bytes_in(), 0u);  // not a byte sent to it
}

TEST_F(Probe, APortAnotherProcessHasOpenIsNotOpened) {
  TwinThread t(twin("1.22.Btn1:"));
  // `sleep` holding the port as its stdin: found in /proc, so the probe does not even open it.
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, t.twin->link().c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK, 0);
  pid_t pid = 0;
  char arg0[] = "/bin/sleep", arg1[] = "30";
  char* argv[] = {arg0, arg1, nullptr};
  ASSERT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv, environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  // Until the child has exec'd (between fork and exec it holds the port under this test's
  // name) and the twin, polling on its own thread, has counted sleep's open: the count taken
  // before that moved by one later (seen under ctest -j2), as if the probe had opened it.
  for (int i = 0; i < 500 && (port_holder(t.twin->link()).find("(sleep)") == std::string::npos || t.twin->opens() < 1);
       ++i)
    std::this_thread::sleep_for(10ms);
  const int opens = t.twin->opens();
  auto found = probe_ports({t.twin->link()}, fast);
  ::kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].problem, "in use by pid " + std::to_string(pid) + " (sleep): not opened");
  EXPECT_EQ(t.twin->bytes_in(), 0u);
  EXPECT_EQ(t.twin->opens(), opens);
}

TEST_F(Probe, SomethingThatIsNotAMobiFlightBoardSaysSo) {
  TwinThread t(twin(""));
  t.twin->set_silent(true);
  auto found = probe_ports({t.twin->link()}, fast);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_FALSE(found[0].info);
  EXPECT_NE(found[0].problem.find("no answer to kGetInfo"), std::string::npos) << found[0].problem;
}

}  // namespace
}  // namespace pb::mobiflight
