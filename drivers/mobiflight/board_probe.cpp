#include "drivers/mobiflight/board_probe.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <filesystem>
#include <fstream>
#include <memory>

namespace pb::mobiflight {

namespace fs = std::filesystem;

std::string port_holder(const std::string& path) {
  struct stat target {};
  if (::stat(path.c_str(), &target) != 0) return "";
  const std::string self = std::to_string(::getpid());
  std::error_code ec;
  for (fs::directory_iterator proc("/proc", ec), end; !ec && proc != end; proc.increment(ec)) {
    const std::string pid = proc->path().filename().string();
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos || pid == self) continue;
    std::error_code fec;
    for (fs::directory_iterator fd(proc->path() / "fd", fec), fend; !fec && fd != fend; fd.increment(fec)) {
      struct stat st {};
      if (::stat(fd->path().c_str(), &st) != 0) continue;
      if (st.st_rdev == target.st_rdev && S_ISCHR(st.st_mode) && S_ISCHR(target.st_mode)) {
        std::ifstream comm(proc->path() / "comm");
        std::string name;
        std::getline(comm, name);
        return "pid " + pid + (name.empty() ? "" : " (" + name + ")");
      }
    }
  }
  return "";
}

namespace {

struct Probe final : BoardSession::Listener {
  ProbedPort result;
  std::unique_ptr<BoardSession> session;
  bool done = false;

  bool on_identified(const BoardInfo& info) override {
    result.info = info;
    return true;
  }
  bool on_config(const BoardConfig& c) override {
    result.config = c;
    finish();
    return false;
  }
  void on_input(const Event&) override {}
  void on_ready(bool) override { finish(); }
  void on_reset(const std::string&) override {}
  void on_down(const std::string& why) override {
    result.problem = why;
    done = true;
  }
  void on_trouble(const std::string& why) override {
    result.problem = why;
    finish();
  }
  void finish() {
    done = true;
    if (session) session->close(std::chrono::milliseconds(0));
  }
};

}  // namespace

std::vector<ProbedPort> probe_ports(const std::vector<std::string>& ports, SessionTiming timing) {
  boost::asio::io_context loop;
  std::vector<std::unique_ptr<Probe>> probes;
  for (const auto& port : ports) {
    auto p = std::make_unique<Probe>();
    p->result.port = port;
    if (auto holder = port_holder(port); !holder.empty()) {
      p->result.problem = "in use by " + holder + ": not opened";
      p->done = true;
    } else {
      p->session = std::make_unique<BoardSession>(loop, port, timing);
      p->session->set_listener(p.get());
      std::string why;
      if (!p->session->open(&why)) {
        p->result.problem = why;
        p->done = true;
      }
    }
    probes.push_back(std::move(p));
  }
  // Long enough for a boot wait, three kGetInfo tries and a kGetConfig.
  const auto limit = std::chrono::steady_clock::now() + timing.boot_wait + timing.reply_timeout * 5;
  auto all_done = [&] {
    for (const auto& p : probes)
      if (!p->done) return false;
    return true;
  };
  while (!all_done() && std::chrono::steady_clock::now() < limit) {
    loop.restart();
    loop.run_for(std::chrono::milliseconds(20));
  }
  std::vector<ProbedPort> out;
  for (auto& p : probes) {
    if (!p->done && p->result.problem.empty()) p->result.problem = "no complete answer in time";
    if (p->session) p->session->close(std::chrono::milliseconds(0));
    out.push_back(std::move(p->result));
  }
  return out;
}

}  // namespace pb::mobiflight
