#pragma once
// A child process for tests that run build/bin/panelbridge for real: spawn with arguments and
// environment, send signals, wait with a timeout, read what it wrote to stdout and stderr.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace pb::test {

class ChildProcess {
 public:
  ChildProcess(std::vector<std::string> args, std::vector<std::string> extra_env = {})
      : out_path_(temp_path("out")), err_path_(temp_path("err")) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    // Nothing else of the test's: Asio opens sockets without CLOEXEC, and a child holding a
    // stand-in's port keeps the stand-in from restarting on it (and skews its fd counts).
    posix_spawn_file_actions_addclosefrom_np(&fa, 3);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_store;
    for (char** e = environ; *e; ++e) env_store.emplace_back(*e);
    for (auto& e : extra_env) env_store.push_back(e);
    std::vector<char*> envp;
    for (auto& e : env_store) envp.push_back(e.data());
    envp.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), envp.data()) != 0)
      throw std::runtime_error("cannot spawn " + args[0]);
    posix_spawn_file_actions_destroy(&fa);
  }
  ~ChildProcess() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      waitpid(pid_, &st, 0);
    }
    std::remove(out_path_.c_str());
    std::remove(err_path_.c_str());
  }
  void signal(int sig) { ::kill(pid_, sig); }
  // Exit status, or -1 if it did not exit within the timeout (then it is killed). Always looks
  // once, so wait(0ms) asks whether it has exited by now.
  int wait(std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      int st = 0;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        exited_ = true;
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      }
      if (std::chrono::steady_clock::now() >= until) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  std::string out() const { return slurp(out_path_); }
  std::string err() const { return slurp(err_path_); }
  pid_t pid() const { return pid_; }

  static std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  static std::string temp_path(const char* tag) {
    static int n = 0;
    return (std::filesystem::temp_directory_path() /
            ("pb-test-" + std::to_string(getpid()) + "-" + tag + "-" + std::to_string(n++))).string();
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  std::string out_path_, err_path_;
};

inline std::string panelbridge_binary() { return std::string(PB_BINARY_DIR) + "/bin/panelbridge"; }

// The command line of `panelbridge run --config CONFIG --record RECORD`.
inline std::vector<std::string> run_recording(const std::string& config, const std::string& record) {
  return {panelbridge_binary(), "run", "--config", config, "--record", record};
}

}  // namespace pb::test
