#pragma once
// A real `panelbridge run --web` for the console's tests: a panel file in a temporary folder,
// the port the daemon chose (read from its log), its recording, and a clean stop.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>

#include "support/child_process.hpp"
#include "web_client.hpp"

namespace pb::test {

// The console tests' sim panel: knobs/axis.X to sim/test/rpm (1024 counts are 3000 RPM), the
// rpm animation (3000 RPM are 270 degrees of the dial) driving gauges/servo.0, and
// gauges/lamp.0 lit above 1000 RPM. `head` opens the file (a comment, `panel: NAME`);
// `knob_channels` are the sim's lines for axis.X and axis.Y.
inline std::string console_panel(const std::string& head, const std::string& knob_channels) {
  return head +
         "devices:\n"
         "  knobs:\n"
         "    driver: sim\n"
         "    channels:\n" +
         knob_channels +
         "  gauges: { driver: sim, outputs: [servo.0, lamp.0] }\n"
         "inputs:\n"
         "  - from: knobs/axis.X\n"
         "    to: sim/test/rpm\n"
         "    calibrate: [[0, 0], [1024, 3000]]\n"
         "animations:\n"
         "  rpm:\n"
         "    anim: |\n"
         "      ANIM_begin\n"
         "        ANIM_rotate 0 0 -1 0 270 0 3000 sim/test/rpm\n"
         "      ANIM_end\n"
         "outputs:\n"
         "  - from: rpm.rotation\n"
         "    to: gauges/servo.0\n"
         "    calibrate: [[0, 1000], [270, 2000]]   # guessed\n"
         "    limits: [900, 2100]\n"
         "    slew: 400\n"
         "    park: 0\n"
         "  - from: sim/test/rpm\n"
         "    to: gauges/lamp.0\n"
         "    threshold: 1000\n"
         "    park: 0\n";
}

// Known values: axis.X is 512 of 1024 -> 1500 RPM -> 135 degrees -> 1500 us. axis.Y is named
// by nothing (learn sees it).
inline const std::string kWebPanel = console_panel(
    "# a panel for the console tests\n"
    "panel: webtest\n",
    "      axis.X: { generate: constant, value: 512 }   # the RPM knob\n"
    "      axis.Y: { generate: constant, value: 100 }\n");

class WebDaemon {
 public:
  explicit WebDaemon(const std::string& panel_text, std::vector<std::string> extra_args = {},
                     std::vector<std::string> env = {}, const std::string& listen = "127.0.0.1:0") {
    dir_ = std::filesystem::temp_directory_path() / ("pb-web-" + std::to_string(::getpid()) + "-" + std::to_string(count()++));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    panel_ = (dir_ / "panel.yaml").string();
    std::ofstream(panel_, std::ios::binary) << panel_text;
    record_ = (dir_ / "record.jsonl").string();
    // listen "": no --web (the panel's own web: section decides).
    std::vector<std::string> args{panelbridge_binary(), "run", "--config", panel_, "--record", record_};
    if (!listen.empty()) {
      args.push_back("--web");
      args.push_back(listen);
    }
    for (auto& a : extra_args) args.push_back(a);
    child_ = std::make_unique<ChildProcess>(args, env);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    static const std::regex re("web console on http://[^:]+:([0-9]+)/");
    while (std::chrono::steady_clock::now() < until && port_ == 0) {
      std::smatch m;
      const auto err = child_->err();
      if (std::regex_search(err, m, re)) port_ = static_cast<std::uint16_t>(std::stoi(m[1]));
      else std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ~WebDaemon() {
    stop();
    std::filesystem::remove_all(dir_);
  }
  int stop() {
    if (stopped_) return rc_;
    stopped_ = true;
    child_->signal(SIGTERM);
    rc_ = child_->wait(std::chrono::seconds(20));
    return rc_;
  }
  std::uint16_t port() const { return port_; }
  std::string origin() const { return "http://127.0.0.1:" + std::to_string(port_); }
  const std::string& panel() const { return panel_; }
  const std::string& record() const { return record_; }
  std::filesystem::path dir() const { return dir_; }
  std::string log() const { return child_->err(); }
  pid_t pid() const { return child_->pid(); }
  void signal(int sig) { child_->signal(sig); }
  // Writes a new panel file (as an editor would) and reloads it (SIGHUP).
  void rewrite_and_reload(const std::string& text) {
    std::ofstream(panel_, std::ios::binary | std::ios::trunc) << text;
    signal(SIGHUP);
  }
  // How many times the log says `what`.
  std::size_t count_in_log(const std::string& what) const {
    const auto text = log();
    std::size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
    return n;
  }

  nlohmann::json snapshot(std::uint16_t port = 0) const {
    auto r = http(port ? port : port_, "GET", "/api/snapshot");
    return r.status == 200 ? nlohmann::json::parse(r.body) : nlohmann::json();
  }
  // Polls the snapshot (of the console on `port`, by default the first) until `pred` holds
  // (or the limit passes); the last snapshot.
  template <class Pred>
  nlohmann::json wait_for(Pred pred, std::uint16_t port = 0, std::chrono::seconds limit = std::chrono::seconds(30)) const {
    nlohmann::json s;
    const auto until = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < until) {
      s = snapshot(port);
      if (!s.is_null() && pred(s)) return s;
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
    }
    return s;
  }
  // Waits until the log says `what` at least `times` times (or the limit passes).
  bool wait_for_log(const std::string& what, std::size_t times = 1, std::chrono::seconds limit = std::chrono::seconds(30)) const {
    const auto until = std::chrono::steady_clock::now() + limit;
    while (count_in_log(what) < times) {
      if (std::chrono::steady_clock::now() > until) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
    }
    return true;
  }

 private:
  static int& count() {
    static int n = 0;
    return n;
  }
  std::filesystem::path dir_;
  std::string panel_, record_;
  std::unique_ptr<ChildProcess> child_;
  std::uint16_t port_ = 0;
  bool stopped_ = false;
  int rc_ = -1;
};

inline std::string slurp_file(const std::string& path) { return ChildProcess::slurp(path); }

// kWebPanel running and measured: the servo at 1500 us.
inline bool settled(const nlohmann::json& s) {
  return s.contains("outputs") && s["outputs"].size() == 2 && s["outputs"][0]["device_value"] == 1500.0;
}

// Reads the WebSocket until a reply to `op` comes (states in between are skipped); null if none.
inline nlohmann::json reply_to(WsClient& ws, const std::string& op) {
  for (int i = 0; i < 2000; ++i) {
    auto m = ws.read(30);
    if (!m) return nullptr;
    auto j = nlohmann::json::parse(*m, nullptr, false);
    if (j.is_object() && j.value("type", "") == "reply" && j.value("op", "") == op) return j;
  }
  return nullptr;
}

// The recorded writes of one device channel: {t, value}.
inline std::vector<std::pair<double, double>> recorded_writes(const std::string& record, const std::string& device,
                                                              const std::string& channel) {
  std::vector<std::pair<double, double>> out;
  std::istringstream in(slurp_file(record));
  std::string line;
  while (std::getline(in, line)) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_object() && j.value("device", "") == device && j.value("channel", "") == channel)
      out.emplace_back(j["t"].get<double>(), j["value"].get<double>());
  }
  return out;
}

}  // namespace pb::test
