#pragma once
// A real Mosquitto for a test: its own config in a temporary folder, listeners on free loopback
// ports, persistence off; started by the test, SIGKILLed and started again on the same ports
// ("the broker lost and back"), killed at the end.
//
//   PB_REQUIRE_MOSQUITTO();                  // skips (fails in CI: PB_CI=1) without /usr/sbin/mosquitto
//   pb::mqtt::testing::MosquittoBroker broker({.password = true, .tls = true});
//   ASSERT_TRUE(broker.start()) << broker.log();
//   broker.port();        // anonymous listener
//   broker.auth_port();   // password_file listener (user "panel", password "secret")
//   broker.tls_port();    // TLS listener, certificate for localhost and 127.0.0.1 (broker.ca_file())
//
// TLS needs /usr/bin/openssl to make a CA; without it tls_error() says so (tests skip on it).
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "support/child_process.hpp"

#include "support/skip_or_fail.hpp"

namespace pb::mqtt::testing {

inline constexpr const char* kMosquitto = "/usr/sbin/mosquitto";
inline constexpr const char* kMosquittoPasswd = "/usr/bin/mosquitto_passwd";
inline constexpr const char* kOpenssl = "/usr/bin/openssl";

inline bool executable(const char* path) { return ::access(path, X_OK) == 0; }

#define PB_REQUIRE_MOSQUITTO()                                                                                      \
  do {                                                                                                              \
    if (!::pb::mqtt::testing::executable(::pb::mqtt::testing::kMosquitto))                                          \
      PB_SKIP_OR_FAIL("no MQTT broker at " << ::pb::mqtt::testing::kMosquitto                                       \
                      << ": the share link's tests need one (apt-get install mosquitto, scripts/packages.txt [test])"); \
  } while (0)

// A TCP port on 127.0.0.1 that was free a moment ago.
inline std::uint16_t free_tcp_port() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(s);
  return ntohs(a.sin_port);
}

// True once something accepts TCP connections on 127.0.0.1:port.
inline bool accepts_on(std::uint16_t port) {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(port);
  const bool ok = ::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(s);
  return ok;
}

// Runs a tool to its end; true on exit 0. Its output goes to *out.
inline bool run_tool(std::vector<std::string> args, std::string* out = nullptr) {
  test::ChildProcess p(std::move(args));
  const int rc = p.wait(std::chrono::seconds(30));
  if (out) *out = p.out() + p.err();
  return rc == 0;
}

struct BrokerOptions {
  bool password = false;  // a second listener that wants user "panel", password "secret"
  bool tls = false;       // a third listener with TLS
};

class MosquittoBroker {
 public:
  static constexpr const char* kUser = "panel";
  static constexpr const char* kPassword = "secret";

  explicit MosquittoBroker(BrokerOptions o = {}) : opts_(o) {
    char tmpl[] = "/tmp/pb-mosquitto-XXXXXX";
    dir_ = ::mkdtemp(tmpl);
    port_ = free_tcp_port();
    if (o.password) auth_port_ = free_tcp_port();
    if (o.tls) tls_port_ = free_tcp_port();
    if (o.password) make_password_file();
    if (o.tls) make_certificates();
    write_config();
  }
  ~MosquittoBroker() {
    kill9();
    std::filesystem::remove_all(dir_);
  }
  MosquittoBroker(const MosquittoBroker&) = delete;
  MosquittoBroker& operator=(const MosquittoBroker&) = delete;

  // Starts it (again, on the same ports) and waits until every listener accepts.
  bool start() {
    kill9();
    proc_ = std::make_unique<test::ChildProcess>(std::vector<std::string>{kMosquitto, "-c", dir_ + "/mosquitto.conf"});
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < until) {
      if (proc_->wait(std::chrono::milliseconds(0)) != -1) break;  // it exited: see log()
      bool all = accepts_on(port_);
      if (auth_port_) all = all && accepts_on(auth_port_);
      if (tls_port_) all = all && accepts_on(tls_port_);
      if (all) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    last_log_ = proc_->err() + proc_->out();
    return false;
  }
  // As a crash or a pulled plug: no goodbye to any client.
  void kill9() {
    if (!proc_) return;
    last_log_ = proc_->err() + proc_->out();
    proc_->signal(SIGKILL);
    proc_->wait(std::chrono::seconds(10));
    proc_.reset();
  }
  bool running() { return proc_ && proc_->wait(std::chrono::milliseconds(0)) == -1; }

  std::uint16_t port() const { return port_; }
  std::uint16_t auth_port() const { return auth_port_; }
  std::uint16_t tls_port() const { return tls_port_; }
  const std::string& dir() const { return dir_; }
  std::string ca_file() const { return dir_ + "/ca.crt"; }
  std::string other_ca_file() const { return dir_ + "/other-ca.crt"; }  // a CA that signed nothing of ours
  // Empty when the listeners asked for could be set up; else why not (a test skips on it).
  const std::string& setup_error() const { return setup_error_; }
  // What the broker wrote (for a failing assertion's message).
  std::string log() const { return proc_ ? proc_->err() + proc_->out() : last_log_; }

  // A password file for the link (mode 0600, the password and a newline).
  std::string client_password_file(const std::string& password = kPassword) const {
    const std::string p = dir_ + "/client-" + password + ".pass";
    std::ofstream(p) << password << "\n";
    ::chmod(p.c_str(), 0600);
    return p;
  }

 private:
  void make_password_file() {
    if (!executable(kMosquittoPasswd)) {
      setup_error_ = std::string("no ") + kMosquittoPasswd + " (package mosquitto) to write a password file";
      return;
    }
    std::string out;
    if (!run_tool({kMosquittoPasswd, "-c", "-b", dir_ + "/passwd", kUser, kPassword}, &out))
      setup_error_ = "mosquitto_passwd failed: " + out;
    ::chmod((dir_ + "/passwd").c_str(), 0600);
  }

  void make_certificates() {
    if (!executable(kOpenssl)) {
      setup_error_ = std::string("no ") + kOpenssl + " to make a test CA (apt-get install openssl)";
      return;
    }
    std::ofstream(dir_ + "/san.cnf") << "subjectAltName=DNS:localhost,IP:127.0.0.1\n";
    const std::string ec = "ec_paramgen_curve:prime256v1";
    std::string out;
    const bool ok =
        run_tool({kOpenssl, "req", "-x509", "-newkey", "ec", "-pkeyopt", ec, "-nodes", "-keyout", dir_ + "/ca.key",
                  "-out", dir_ + "/ca.crt", "-days", "2", "-subj", "/CN=panelbridge test CA"},
                 &out) &&
        run_tool({kOpenssl, "req", "-x509", "-newkey", "ec", "-pkeyopt", ec, "-nodes", "-keyout",
                  dir_ + "/other-ca.key", "-out", dir_ + "/other-ca.crt", "-days", "2", "-subj", "/CN=another CA"},
                 &out) &&
        run_tool({kOpenssl, "req", "-newkey", "ec", "-pkeyopt", ec, "-nodes", "-keyout", dir_ + "/server.key", "-out",
                  dir_ + "/server.csr", "-subj", "/CN=localhost"},
                 &out) &&
        run_tool(
            {kOpenssl, "x509", "-req", "-in", dir_ + "/server.csr", "-CA", dir_ + "/ca.crt", "-CAkey", dir_ + "/ca.key",
             "-CAcreateserial", "-out", dir_ + "/server.crt", "-days", "2", "-extfile", dir_ + "/san.cnf"},
            &out);
    if (!ok) setup_error_ = "openssl could not make the test CA: " + out;
  }

  void write_config() const {
    std::ofstream c(dir_ + "/mosquitto.conf");
    c << "per_listener_settings true\n"
      << "persistence false\n"
      << "log_dest stderr\n"
      << "log_type error\nlog_type warning\nlog_type notice\n";
    // As root mosquitto would switch to the user "mosquitto", who cannot read this folder.
    if (::geteuid() == 0) c << "user root\n";
    c << "listener " << port_ << " 127.0.0.1\nallow_anonymous true\n";
    if (auth_port_)
      c << "listener " << auth_port_ << " 127.0.0.1\nallow_anonymous false\npassword_file " << dir_ << "/passwd\n";
    if (tls_port_)
      c << "listener " << tls_port_ << " 127.0.0.1\nallow_anonymous true\ncafile " << dir_ << "/ca.crt\ncertfile "
        << dir_ << "/server.crt\nkeyfile " << dir_ << "/server.key\n";
  }

  BrokerOptions opts_;
  std::string dir_;
  std::uint16_t port_ = 0, auth_port_ = 0, tls_port_ = 0;
  std::string setup_error_;
  std::unique_ptr<test::ChildProcess> proc_;
  std::string last_log_;
};

}  // namespace pb::mqtt::testing
