#pragma once
// X-Plane's local Web API (12.1.1+) as the X-Plane link's second transport, beside UDP: what
// UDP cannot do. It holds commands (command_set_is_active: a starter key cranks while held) and
// brings data datarefs as text (a station id, the aircraft's ICAO). UDP keeps carrying the fast
// datarefs (the Web API pushes at about 10 Hz). REST and a WebSocket on one port (8086), on the
// caller's io_context, no thread of its own (Boost.Beast).
//
// Lifecycle (every call on the loop thread):
//   1. construct with the port's address, a reconnect policy and a listener that outlives it;
//   2. set_datarefs() / set_commands() any time: the names it subscribes and may hold (ids are
//      looked up by name on every connection: they live one X-Plane session);
//   3. start(): a connection is made in the background: GET /api/capabilities (404: v1, which
//      has no commands), each name looked up, the WebSocket to /api/vN opened and the datarefs
//      subscribed; then on_link_state(true);
//   4. begin_command()/end_command(): a held command; never begun again by the link itself (a
//      lost socket releases every held command at X-Plane; after a reconnect a key must be
//      pressed again: a starter must not crank by itself);
//   5. a lost socket, a refused request (403: X-Plane's "Disable Incoming Traffic"), an X-Plane
//      that is not there: on_link_state(false, why) (once per streak), every value stale, and a
//      new connection after the backoff;
//   6. stop(): every held command ended (best effort), the socket closed, the listener is not
//      called again. start() may be called again.
// Every answer is checked: a result with a req_id never sent, or an error (invalid_command_id,
// invalid_dataref_id, ...), is counted and said once per streak; the link never throws through
// the loop.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/reconnect_setting.hpp"
#include "links/xplane/web/web_api_config.hpp"

namespace boost::asio {
class io_context;
}

namespace pb::xplane::web {

class WebApiListener {
 public:
  virtual ~WebApiListener() = default;
  // Connected (looked up, subscribed) or not; `why` is a sentence for the log.
  virtual void on_link_state(bool connected, std::string_view why) = 0;
  // A value of datarefs()[slot]: a data dataref as its text, any other as its number.
  virtual void on_text(std::size_t /*slot*/, std::string_view /*text*/) {}
  virtual void on_value(std::size_t /*slot*/, double /*value*/) {}
  // Everything delivered since the connection is no longer measured (the socket was lost).
  virtual void on_outage() {}
  // A problem that changes no state (an unknown command, a refused request), once per streak.
  virtual void on_problem(std::string_view /*what*/) {}
};

struct WebApiCounters {
  std::uint64_t connects = 0, requests = 0, updates = 0, results_failed = 0, unknown_req_ids = 0, malformed = 0;
  std::uint64_t commands_begun = 0, commands_ended = 0;
};

class WebApiLink {
 public:
  WebApiLink(boost::asio::io_context& loop, WebApiConfig config, config::Reconnect policy, WebApiListener& listener);
  ~WebApiLink();  // stop()s
  WebApiLink(const WebApiLink&) = delete;
  WebApiLink& operator=(const WebApiLink&) = delete;

  void set_datarefs(std::vector<std::string> names);
  void set_commands(std::vector<std::string> names);
  // Begins holding `name` (one of set_commands()); false with *why when it cannot now: not
  // connected, API v1 (no commands), or X-Plane has no such command.
  bool begin_command(std::string_view name, std::string* why);
  void end_command(std::string_view name);

  void start();
  void stop();

  bool connected() const;
  int version() const;  // the API version in use (0: not known yet)
  // "connected (X-Plane 12.1.4, API v2)", "connecting to 127.0.0.1:8086 (retry in 2 s: ...)".
  std::string state_text() const;
  WebApiCounters counters() const;

 private:
  class Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace pb::xplane::web
