#pragma once
// The web console of a running panel: the web::WebServer on the host's loop and what its
// pages may see and do (web::ConsoleBackend): the state as JSON, the output test mode (one
// owner per output, ended by the page, by the page closing, or after test_idle seconds without a
// move), lamp tests, and saving edits of the panel file in place (console_save.cpp) followed
// by the same reload as SIGHUP.
#include <boost/asio/steady_timer.hpp>
#include <nlohmann/json.hpp>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "daemon/console/web/console_host.hpp"
#include "daemon/console/web/console_test_owners.hpp"
#include "daemon/console/web/server/web_server.hpp"

namespace pb::daemon {

// Where the console listens and what it allows (the panel's `web:` section and `--web`).
struct WebConsoleOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8088;
  std::optional<std::string> token_file;
  bool read_only = false;
  double test_idle = 60;  // seconds: a test with no move from its page this long ends by itself
  bool operator==(const WebConsoleOptions&) const = default;
};

class WebConsole final : public web::ConsoleBackend {
 public:
  using Options = WebConsoleOptions;
  WebConsole(ConsoleHost& host, Options options);
  ~WebConsole() override;

  std::optional<std::string> start();
  void stop();
  // The host reloaded (ok) or kept the running panel: every test has ended (the old runtime
  // ended them), the pages get the new state at once.
  void after_reload(bool ok);
  std::uint16_t port() const;
  const Options& options() const { return options_; }

  // web::ConsoleBackend
  std::string state_json() override;
  web::HttpReply get(std::string_view target) override;
  web::HttpReply post(std::string_view target, std::string_view body) override;
  std::string message(std::uint64_t client, std::string_view text) override;
  void client_closed(std::uint64_t client) override;

 private:
  std::string learn(std::string_view op);  // learn_start, learn_pick
  std::optional<std::string> test(std::uint64_t client, std::size_t output, double value);
  void end_tests(const std::vector<std::size_t>& outputs);  // back to their inputs (by their slew)
  void arm_idle();  // the timer for the next test to go idle (on the runtime's clock)
  web::HttpReply save(std::string_view body);  // console_save.cpp
  web::HttpReply file_reply() const;           // console_save.cpp
  bool can_save(std::string* why) const;       // console_save.cpp

  ConsoleHost& host_;
  Options options_;
  std::unique_ptr<web::WebServer> server_;
  TestOwners tests_;
  std::unique_ptr<boost::asio::steady_timer> idle_timer_;
  std::optional<std::uint64_t> learn_reloads_;  // the host's reload count at the learn's Start
  bool token_required_ = false;
  std::string token_path_;
};

}  // namespace pb::daemon
