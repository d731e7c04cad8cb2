#include "links/xplane/web/web_api_link.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <deque>
#include <map>
#include <set>

#include "io/backoff.hpp"
#include "links/xplane/web/web_messages.hpp"

namespace pb::xplane::web {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using boost::system::error_code;
using Clock = std::chrono::steady_clock;

namespace {
constexpr auto kRequestTimeout = std::chrono::seconds(5);
constexpr std::size_t kMaxMessage = 1 << 20;  // a cockpit's dataref values fit many times over
}  // namespace

class WebApiLink::Impl : public std::enable_shared_from_this<Impl> {
 public:
  Impl(asio::io_context& io, WebApiConfig cfg, config::Reconnect policy, WebApiListener& listener)
      : io_(io), cfg_(std::move(cfg)), listener_(listener), backoff_(policy.first, policy.max), retry_(io),
        resolver_(io) {}

  void set_datarefs(std::vector<std::string> names) {
    if (names == datarefs_) return;
    datarefs_ = std::move(names);
    if (!connected_) return;  // looked up on connecting
    // A reload changed them: the slots moved, so every id is looked up again, on the open
    // socket (held commands stay held).
    dataref_ids_.clear();
    send(unsubscribe_all_message(next_req_++), "unsubscribe");
    lookup_next(0, false, [this] { resubscribe(); });
  }
  void set_commands(std::vector<std::string> names) {
    commands_ = std::move(names);
    // A reload added some: looked up now, on the open socket.
    if (connected_ && version_ >= 2) lookup_missing_commands(0);
  }

  bool begin_command(std::string_view name, std::string* why) {
    if (!connected_) return set_why(why, "the Web API is not connected (" + state_text() + ")");
    if (version_ < 2) return set_why(why, "X-Plane's Web API v1 (X-Plane 12.1.1-12.1.3) cannot hold commands: 12.1.4 or newer can");
    auto it = command_ids_.find(std::string(name));
    if (it == command_ids_.end()) return set_why(why, "X-Plane has no command " + std::string(name));
    send(set_command_message(next_req_++, it->second, true), "command " + std::string(name));
    held_.insert(std::string(name));
    ++c_.commands_begun;
    return true;
  }
  void end_command(std::string_view name) {
    auto h = held_.find(std::string(name));
    if (h == held_.end()) return;  // never begun on this connection (X-Plane released it with the socket)
    held_.erase(h);
    auto it = command_ids_.find(std::string(name));
    if (!connected_ || it == command_ids_.end()) return;
    send(set_command_message(next_req_++, it->second, false), "command " + std::string(name));
    ++c_.commands_ended;
  }

  void start() {
    if (running_) return;
    if (closing_) close_now();
    running_ = true;
    connect();
  }
  void stop() {
    if (!running_) return;
    // Every held command ended in words (a closing socket releases them at X-Plane anyway, but
    // a proxy between may keep it open a while).
    for (const auto& name : std::vector<std::string>(held_.begin(), held_.end())) end_command(name);
    running_ = false;
    retry_.cancel();
    resolver_.cancel();
    http_.reset();
    rest_queue_.clear();
    if (ws_ && connected_ && (writing_ || !queue_.empty())) {
      // What is queued (the ends) is written first, then the socket closes; a second at most.
      connected_ = false;
      closing_ = true;
      retry_.expires_after(std::chrono::seconds(1));
      retry_.async_wait([this, self = shared_from_this()](const error_code& ec) {
        if (!ec && closing_) close_now();
      });
      return;
    }
    close_now();
  }
  void close_now() {
    connected_ = false;
    closing_ = false;
    ++generation_;
    if (ws_) {
      error_code ignored;
      beast::get_lowest_layer(*ws_).socket().close(ignored);
      ws_.reset();
    }
    queue_.clear();
    pending_.clear();
    writing_ = false;
  }

  bool connected() const { return connected_; }
  int version() const { return version_; }
  std::string state_text() const {
    const std::string at = cfg_.host + ":" + std::to_string(cfg_.port);
    if (connected_)
      return "connected to " + at + " (X-Plane " + (xplane_version_.empty() ? "12" : xplane_version_) + ", API v" +
             std::to_string(version_) +
             (version_ < 2 ? "; v1 cannot hold commands: X-Plane 12.1.4 or newer can)" : ")");
    if (!running_) return "stopped";
    return "connecting to " + at + (last_problem_.empty() ? "" : " (" + last_problem_ + ")");
  }
  WebApiCounters counters() const { return c_; }

 private:
  static bool set_why(std::string* why, const std::string& w) {
    if (why) *why = w;
    return false;
  }

  // ---- one connection: capabilities, look-ups, the WebSocket ----

  void connect() {
    if (!running_) return;
    const auto gen = ++generation_;
    version_ = 0;
    dataref_ids_.clear();
    command_ids_.clear();
    held_.clear();
    resolver_.async_resolve(cfg_.host, std::to_string(cfg_.port),
                            [this, self = shared_from_this(), gen](const error_code& ec, tcp::resolver::results_type r) {
                              if (gen != generation_) return;
                              if (ec) return failed("cannot resolve " + cfg_.host + ": " + ec.message());
                              endpoints_ = r;
                              get("/api/capabilities", [this](int status, const std::string& body) {
                                on_capabilities(status, body);
                              });
                            });
  }

  void on_capabilities(int status, const std::string& body) {
    if (status == 404) {  // 12.1.1-12.1.3: v1 only, no capabilities endpoint
      version_ = 1;
    } else if (status == 200) {
      std::string why;
      auto c = parse_capabilities(body, &why);
      if (!c) return failed("GET /api/capabilities: " + why);
      version_ = std::min(c->best(), 3);
      xplane_version_ = c->xplane_version;
    } else {
      return refused("GET /api/capabilities", status, body);
    }
    lookup_next(0, false, [this] {
      if (version_ >= 2) return lookup_next(0, true, [this] { open_websocket(); });
      open_websocket();
    });
  }

  // Looks up datarefs_[i] (or commands_[i] when `commands`) and the rest after it, then `then`;
  // one name per request: a name X-Plane does not know answers 404 for the whole request.
  void lookup_next(std::size_t i, bool commands, std::function<void()> then) {
    const auto& names = commands ? commands_ : datarefs_;
    if (i >= names.size()) return then();
    const std::string path = "/api/v" + std::to_string(version_) + (commands ? "/commands?" : "/datarefs?") +
                             lookup_query({names[i]});
    get(path, [this, i, commands, then = std::move(then)](int status, const std::string& body) mutable {
      const auto& names = commands ? commands_ : datarefs_;
      if (status == 200) {
        if (auto found = parse_lookup(body); found && !found->empty()) {
          if (commands) command_ids_[names[i]] = found->front().id;
          else dataref_ids_[found->front().id] = i;
        }
      } else if (status == 404) {
        problem(std::string("X-Plane has no ") + (commands ? "command " : "dataref ") + names[i] +
                " (a plugin's or an aircraft's own exists only while it is loaded)");
      } else {
        return refused("GET " + std::string(commands ? "commands" : "datarefs"), status, body);
      }
      lookup_next(i + 1, commands, std::move(then));
    });
  }

  void lookup_missing_commands(std::size_t from) {
    for (std::size_t i = from; i < commands_.size(); ++i)
      if (!command_ids_.contains(commands_[i]))
        return lookup_next(i, true, [] {});  // the rest after it too (a known one is looked up again: harmless)
  }

  void open_websocket() {
    const auto gen = generation_;
    ws_ = std::make_unique<websocket::stream<beast::tcp_stream>>(io_);
    ws_->read_message_max(kMaxMessage);
    beast::get_lowest_layer(*ws_).expires_after(kRequestTimeout);
    beast::get_lowest_layer(*ws_).async_connect(endpoints_, [this, self = shared_from_this(), gen](const error_code& ec,
                                                                                                     const tcp::endpoint&) {
      if (gen != generation_) return;
      if (ec) return failed("cannot connect the WebSocket: " + ec.message());
      beast::get_lowest_layer(*ws_).expires_never();
      ws_->set_option(websocket::stream_base::timeout::suggested(beast::role_type::client));
      ws_->async_handshake(cfg_.host, "/api/v" + std::to_string(version_),
                           [this, self, gen](const error_code& e) {
                             if (gen != generation_) return;
                             if (e) return failed("the WebSocket handshake: " + e.message());
                             connected_ = true;
                             ++c_.connects;
                             backoff_.reset();
                             read();
                             resubscribe();
                             failing_ = false;
                             last_problem_.clear();
                             listener_.on_link_state(true, "X-Plane's Web API at " + cfg_.host + ":" +
                                                               std::to_string(cfg_.port) + ": " + state_text());
                           });
    });
  }

  void resubscribe() {
    std::vector<std::int64_t> ids;
    for (const auto& [id, slot] : dataref_ids_) ids.push_back(id);
    if (!ids.empty()) send(subscribe_message(next_req_++, ids), "subscribe");
  }

  // ---- the WebSocket ----

  void send(std::string text, std::string what) {
    pending_[next_req_ - 1] = std::move(what);
    queue_.push_back(std::move(text));
    if (!writing_) write_next();
  }
  void write_next() {
    if (!ws_) return;
    if (queue_.empty()) {
      if (closing_) close_gracefully();
      return;
    }
    writing_ = true;
    const auto gen = generation_;
    ws_->text(true);
    ws_->async_write(asio::buffer(queue_.front()), [this, self = shared_from_this(), gen](const error_code& ec, std::size_t) {
      if (gen != generation_) return;
      writing_ = false;
      if (ec) return lost("writing to the WebSocket: " + ec.message());
      queue_.pop_front();
      write_next();
    });
  }
  void close_gracefully() {
    const auto gen = generation_;
    ws_->async_close(websocket::close_code::normal, [this, self = shared_from_this(), gen](const error_code&) {
      if (gen == generation_) close_now();
    });
  }
  void read() {
    const auto gen = generation_;
    ws_->async_read(rx_, [this, self = shared_from_this(), gen](const error_code& ec, std::size_t) {
      if (gen != generation_) return;
      if (ec) return lost("the WebSocket closed: " + ec.message());
      const std::string text = beast::buffers_to_string(rx_.data());
      rx_.consume(rx_.size());
      if (!running_) return read();  // stopping: the ends are being written; nothing is delivered
      on_message(text);
      if (gen == generation_) read();
    });
  }

  void on_message(const std::string& text) {
    std::string why;
    auto m = parse_incoming(text, &why);
    if (!m) {
      ++c_.malformed;
      return problem("a malformed message from X-Plane's Web API: " + why);
    }
    if (auto* r = std::get_if<Result>(&*m)) {
      auto it = pending_.find(r->req_id);
      if (it == pending_.end()) {
        ++c_.unknown_req_ids;
        return problem("X-Plane answered a request it was never sent (req_id " + std::to_string(r->req_id) + ")");
      }
      const std::string what = it->second;
      pending_.erase(it);
      if (!r->success) {
        ++c_.results_failed;
        problem(what + " refused by X-Plane: " + r->error_code + (r->error_message.empty() ? "" : " (" + r->error_message + ")"));
      }
      return;
    }
    if (auto* u = std::get_if<Update>(&*m)) {
      ++c_.updates;
      for (const auto& [id, value] : u->values) {
        auto it = dataref_ids_.find(id);
        if (it == dataref_ids_.end()) continue;
        if (const auto* bytes = std::get_if<std::string>(&value)) listener_.on_text(it->second, text_of(*bytes));
        else if (const auto* v = std::get_if<double>(&value)) listener_.on_value(it->second, *v);
        if (!running_) return;
      }
    }
  }

  // ---- failures ----

  void refused(const std::string& what, int status, const std::string& body) {
    if (status == 403)
      return failed("X-Plane refuses its Web API (403): turn off \"Disable Incoming Traffic\" in X-Plane's Settings, "
                    "Network");
    auto e = parse_error(body);
    failed(what + ": HTTP " + std::to_string(status) + (e ? " " + e->code + " " + e->message : std::string()));
  }

  void problem(const std::string& what) {
    if (what == last_said_problem_) return;  // once per streak
    last_said_problem_ = what;
    listener_.on_problem(what);
  }

  void lost(const std::string& why) {
    if (connected_) listener_.on_outage();
    failed(why);
  }

  void failed(const std::string& why) {
    if (!running_) return close_now();  // stopping: the listener hears no more
    const bool was = connected_;
    connected_ = false;
    held_.clear();  // X-Plane released them with the socket
    pending_.clear();
    queue_.clear();
    writing_ = false;
    ++generation_;
    if (ws_) {
      error_code ignored;
      beast::get_lowest_layer(*ws_).socket().close(ignored);
      ws_.reset();
    }
    http_.reset();
    rest_queue_.clear();
    const auto delay = backoff_.next();
    last_problem_ = "retry in " + std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(delay).count()) +
                    " ms: " + why;
    if (was || !failing_) listener_.on_link_state(false, "X-Plane's Web API at " + cfg_.host + ":" +
                                                              std::to_string(cfg_.port) + ": " + why);
    failing_ = true;
    retry_.expires_after(delay);
    retry_.async_wait([this, self = shared_from_this()](const error_code& ec) {
      if (!ec && running_) connect();
    });
  }

  // ---- REST: one request at a time (queued), each on a connection of its own ----

  using Done = std::function<void(int status, const std::string& body)>;
  void get(const std::string& target, Done done) {
    rest_queue_.emplace_back(target, std::move(done));
    if (!http_) get_next();
  }
  void get_next() {
    if (rest_queue_.empty()) return;
    auto [target, done] = std::move(rest_queue_.front());
    rest_queue_.pop_front();
    ++c_.requests;
    const auto gen = generation_;
    http_ = std::make_unique<Http>(io_);
    http_->req = {http::verb::get, target, 11};
    http_->req.set(http::field::host, cfg_.host);
    http_->req.set(http::field::accept, "application/json");
    http_->stream.expires_after(kRequestTimeout);
    http_->stream.async_connect(endpoints_, [this, self = shared_from_this(), gen, done = std::move(done)](
                                                const error_code& ec, const tcp::endpoint&) mutable {
      if (gen != generation_) return;
      if (ec) return failed("cannot connect to X-Plane's Web API: " + ec.message() + " (is X-Plane 12.1.1 or newer running?)");
      http::async_write(http_->stream, http_->req, [this, self, gen, done = std::move(done)](const error_code& e, std::size_t) mutable {
        if (gen != generation_) return;
        if (e) return failed("sending a request: " + e.message());
        http::async_read(http_->stream, http_->buffer, http_->res,
                         [this, self, gen, done = std::move(done)](const error_code& r, std::size_t) {
                           if (gen != generation_) return;
                           if (r) return failed("reading an answer: " + r.message());
                           const int status = static_cast<int>(http_->res.result_int());
                           const std::string body = http_->res.body();
                           error_code ignored;
                           http_->stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
                           // Done before the next starts: the answer is read before anything else is asked.
                           auto finished = std::move(http_);
                           done(status, body);
                           if (gen == generation_ && !http_) get_next();
                         });
      });
    });
  }

  struct Http {
    explicit Http(asio::io_context& io) : stream(io) {}
    beast::tcp_stream stream;
    beast::flat_buffer buffer;
    http::request<http::empty_body> req;
    http::response<http::string_body> res;
  };

  asio::io_context& io_;
  WebApiConfig cfg_;
  WebApiListener& listener_;
  Backoff backoff_;
  asio::steady_timer retry_;
  tcp::resolver resolver_;
  tcp::resolver::results_type endpoints_;
  std::unique_ptr<Http> http_;  // the request in flight
  std::deque<std::pair<std::string, Done>> rest_queue_;
  std::unique_ptr<websocket::stream<beast::tcp_stream>> ws_;
  beast::flat_buffer rx_;
  std::deque<std::string> queue_;
  bool writing_ = false;
  std::vector<std::string> datarefs_, commands_;
  std::map<std::int64_t, std::size_t> dataref_ids_;  // id -> slot, this connection
  std::map<std::string, std::int64_t> command_ids_;   // name -> id, this connection
  std::set<std::string> held_;                         // begun on this connection
  std::map<std::uint64_t, std::string> pending_;       // req_id -> what it asked
  std::uint64_t next_req_ = 1;
  std::uint64_t generation_ = 0;  // a handler of an earlier connection finds it changed and returns
  int version_ = 0;
  std::string xplane_version_;
  bool running_ = false, connected_ = false, failing_ = false;
  bool closing_ = false;  // stop(): the queued ends are written, then the socket closes
  std::string last_problem_, last_said_problem_;
  WebApiCounters c_;
};

WebApiLink::WebApiLink(asio::io_context& loop, WebApiConfig config, config::Reconnect policy, WebApiListener& listener)
    : impl_(std::make_shared<Impl>(loop, std::move(config), policy, listener)) {}
WebApiLink::~WebApiLink() { impl_->stop(); }
void WebApiLink::set_datarefs(std::vector<std::string> names) { impl_->set_datarefs(std::move(names)); }
void WebApiLink::set_commands(std::vector<std::string> names) { impl_->set_commands(std::move(names)); }
bool WebApiLink::begin_command(std::string_view name, std::string* why) { return impl_->begin_command(name, why); }
void WebApiLink::end_command(std::string_view name) { impl_->end_command(name); }
void WebApiLink::start() { impl_->start(); }
void WebApiLink::stop() { impl_->stop(); }
bool WebApiLink::connected() const { return impl_->connected(); }
int WebApiLink::version() const { return impl_->version(); }
std::string WebApiLink::state_text() const { return impl_->state_text(); }
WebApiCounters WebApiLink::counters() const { return impl_->counters(); }

}  // namespace pb::xplane::web
