#pragma once
// The service manager's side channel (sd_notify(3)): state changes for Type=notify and the
// watchdog keep-alive. Every call is a no-op returning false when NOTIFY_SOCKET is unset (run
// from a shell, in tests), so the daemon calls them unconditionally.
//
// Lifecycle the daemon follows (systemd.service(5)):
//   start → devices open, link up → ready()              (systemctl start returns here)
//   SIGHUP → reloading() … config re-applied → ready()   (READY=1 again ends the reload)
//   SIGTERM → stopping() → drivers parked → exit
//   all along: watchdog_ping() from a timer on the event loop every watchdog_interval(), so a
//   stalled loop stops the pings and systemd restarts the instance (WatchdogSec= in the unit).
// tests/daemon/host/test_watchdog_stall.cpp blocks a host's loop and sees the pings stop.
#include <chrono>
#include <optional>
#include <string_view>

namespace pb::daemon {

class Notifier {
 public:
  // Each returns true when the datagram was sent, false when there is no manager to tell
  // (NOTIFY_SOCKET unset) or sending failed; the daemon has nothing better to do either way.
  bool ready();                            // READY=1
  bool status(std::string_view one_line);  // STATUS=… (newlines become spaces)
  bool reloading();                        // RELOADING=1 + MONOTONIC_USEC=<CLOCK_MONOTONIC µs>
  bool stopping();                         // STOPPING=1
  bool watchdog_ping();                    // WATCHDOG=1

  // How often to ping: half of WATCHDOG_USEC (the manager's advice, sd_watchdog_enabled(3)),
  // or nullopt when no watchdog is armed for this process (WatchdogSec= unset, or
  // WATCHDOG_PID names another process).
  std::optional<std::chrono::microseconds> watchdog_interval() const;

 private:
  bool send(const char* state);
};

}  // namespace pb::daemon
