#include "fake_web_api.hpp"

#include <algorithm>
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cctype>
#include <charconv>
#include <cmath>
#include <deque>
#include <future>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>

#include "beast_names.hpp"

namespace pb::xplane::web::testing {

using boost::system::error_code;

namespace {

using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;

constexpr double kRestMaxDuration = 10.0;  // POST /command/{id}/activate (openapi.json)
constexpr std::size_t kMaxQueuedFrames = 4096;  // a client that stops reading is dropped past it
constexpr std::uint32_t kBodyLimit = 1u << 20;
constexpr const char* kJson = "application/json; charset=utf-8";
// X-Plane's server is Drogon: a path it does not serve gets Drogon's HTML page, not JSON.
constexpr const char* kDrogon404 =
    "<html><head><title>404 Not Found</title></head><body bgcolor=\"white\"><center><h1>404 Not Found</h1>"
    "</center><hr><center>drogon/1.9.1</center></body></html>";

// --- values ---------------------------------------------------------------------------------

bool is_array_type(const std::string& t) { return t == "int_array" || t == "float_array"; }
bool is_int_type(const std::string& t) { return t == "int" || t == "int_array"; }
bool known_type(const std::string& t) {
  return t == "float" || t == "double" || t == "int" || t == "data" || is_array_type(t);
}
// The DatarefValue alternative a value_type holds.
std::size_t alternative_of(const std::string& t) { return t == "data" ? 2 : is_array_type(t) ? 1 : 0; }
double as_type(const std::string& t, double v) { return is_int_type(t) ? std::trunc(v) : v; }

DatarefValue normalized(const std::string& type, DatarefValue v) {
  if (!known_type(type)) throw std::invalid_argument("unknown value_type '" + type + "'");
  if (v.index() != alternative_of(type)) throw std::invalid_argument("the value does not fit value_type " + type);
  if (auto* d = std::get_if<double>(&v)) *d = as_type(type, *d);
  if (auto* a = std::get_if<std::vector<double>>(&v))
    for (auto& x : *a) x = as_type(type, x);
  return v;
}

std::size_t size_of(const DatarefValue& v) {
  if (auto* a = std::get_if<std::vector<double>>(&v)) return a->size();
  if (auto* b = std::get_if<Bytes>(&v)) return b->size();
  return 1;
}

constexpr char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64_encode(const Bytes& in) {
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    std::uint32_t n = static_cast<std::uint32_t>(in[i]) << 16;
    if (i + 1 < in.size()) n |= static_cast<std::uint32_t>(in[i + 1]) << 8;
    if (i + 2 < in.size()) n |= in[i + 2];
    out += kBase64[n >> 18 & 63];
    out += kBase64[n >> 12 & 63];
    out += i + 1 < in.size() ? kBase64[n >> 6 & 63] : '=';
    out += i + 2 < in.size() ? kBase64[n & 63] : '=';
  }
  return out;
}

int base64_digit(char c) {
  const char* at = std::find(kBase64, kBase64 + 64, c);
  return at == kBase64 + 64 ? -1 : static_cast<int>(at - kBase64);
}

std::optional<Bytes> base64_decode(std::string_view s) {
  if (s.size() % 4 != 0) return std::nullopt;
  Bytes out;
  for (std::size_t i = 0; i < s.size(); i += 4) {
    std::uint32_t n = 0;
    int pad = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      const char c = s[i + k];
      int d = 0;
      if (c == '=') {
        if (i + 4 != s.size() || k < 2) return std::nullopt;  // padding only at the very end
        ++pad;
      } else if (pad > 0 || (d = base64_digit(c)) < 0) {
        return std::nullopt;
      }
      n = n << 6 | static_cast<std::uint32_t>(d);
    }
    out.push_back(static_cast<std::uint8_t>(n >> 16));
    if (pad < 2) out.push_back(static_cast<std::uint8_t>(n >> 8));
    if (pad < 1) out.push_back(static_cast<std::uint8_t>(n));
  }
  return out;
}

json element_json(const std::string& type, double v) {
  // Integers travel as JSON integers, as X-Plane sends them.
  if (is_int_type(type) && std::abs(v) < 9e18) return static_cast<std::int64_t>(v);
  return v;
}

json value_json(const FakeDataref& d) {
  if (auto* b = std::get_if<Bytes>(&d.value)) return base64_encode(*b);
  if (auto* a = std::get_if<std::vector<double>>(&d.value)) {
    json out = json::array();
    for (double x : *a) out.push_back(element_json(d.value_type, x));
    return out;
  }
  return element_json(d.value_type, std::get<double>(d.value));
}

// --- errors (the spec's codes and messages) -------------------------------------------------

struct Error {
  std::string code, message;
  bool ok() const { return code.empty(); }
};

Error invalid_dataref_id(const std::string& id) {
  return {"invalid_dataref_id", "Dataref id " + id + " doesn't exist"};
}
Error invalid_command_id(const std::string& id) {
  return {"invalid_command_id", "Command id " + id + " doesn't exist"};
}
Error index_out_of_range() { return {"index_out_of_range", "Dataref array index out of range"}; }
Error not_an_array() { return {"not_an_array", "An index was provided but the dataref is not an array"}; }
Error duration_out_of_range() { return {"duration_out_of_range", "Duration is out of valid range"}; }
Error read_only() { return {"dataref_is_readonly", "Attempted to write to a read-only dataref"}; }
Error mismatch(const std::string& code) {
  return {code,
          "Provided data is too much or not enough to set all elements of the dataref array, or sent an array to "
          "write to a non-array dataref."};
}
// A message of the wrong shape: the spec names no code for it, this one is the fake's.
Error bad_request(const std::string& why) { return {"invalid_request", why}; }

std::optional<std::int64_t> id_of(const json& item) {
  if (!item.is_object() || !item.contains("id") || !item["id"].is_number_integer()) return std::nullopt;
  return item["id"].get<std::int64_t>();
}

std::optional<std::int64_t> parse_int(std::string_view s) {
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

// --- HTTP -----------------------------------------------------------------------------------

std::string percent_decode(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+') {
      out += ' ';
    } else if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
               std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(std::stoi(std::string(s.substr(i + 1, 2)), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

using Query = std::vector<std::pair<std::string, std::string>>;

Query parse_query(std::string_view q) {
  Query out;
  while (!q.empty()) {
    const auto amp = q.find('&');
    const auto part = q.substr(0, amp);
    const auto eq = part.find('=');
    if (!part.empty())
      out.emplace_back(percent_decode(part.substr(0, eq)),
                       eq == std::string_view::npos ? std::string() : percent_decode(part.substr(eq + 1)));
    if (amp == std::string_view::npos) break;
    q.remove_prefix(amp + 1);
  }
  return out;
}

std::vector<std::string> all_of(const Query& q, const std::string& key) {
  std::vector<std::string> out;
  for (const auto& [k, v] : q)
    if (k == key && std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
  return out;
}

std::vector<std::string> segments(std::string_view path) {
  std::vector<std::string> out;
  while (!path.empty()) {
    const auto slash = path.find('/');
    if (slash != 0) out.emplace_back(path.substr(0, slash));
    if (slash == std::string_view::npos) break;
    path.remove_prefix(slash + 1);
  }
  return out;
}

// What a request is, by its method and path alone (counted before any answer, 403 included).
std::string kind_of(http::verb method, const std::vector<std::string>& s, bool upgrade) {
  const bool get = method == http::verb::get;
  if (s.size() < 2 || s[0] != "api") return "http_other";
  if (s.size() == 2 && s[1] == "capabilities" && get && !upgrade) return "capabilities";
  if (s.size() == 2 && upgrade && get) return "websocket";
  if (upgrade || s.size() < 3) return "http_other";
  if (s[2] == "datarefs" && s.size() == 3 && get) return "datarefs";
  if (s[2] == "datarefs" && s.size() == 4 && s[3] == "count" && get) return "datarefs_count";
  const bool value = s[2] == "datarefs" && s.size() == 5 && s[4] == "value";
  if (value && get) return "dataref_value_get";
  if (value && method == http::verb::patch) return "dataref_value_patch";
  if (s[2] == "commands" && s.size() == 3 && get) return "commands";
  if (s[2] == "commands" && s.size() == 4 && s[3] == "count" && get) return "commands_count";
  if (s[2] == "command" && s.size() == 5 && s[4] == "activate" && method == http::verb::post) return "command_activate";
  return "http_other";
}

struct HttpAnswer {
  unsigned status = 404;
  std::string body = kDrogon404;
  std::string content_type = "text/html; charset=utf-8";
  int upgrade_version = 0;  // > 0: accept the WebSocket (API version N of /api/vN)
};

HttpAnswer json_answer(unsigned status, const json& body) { return {status, body.dump(), kJson, 0}; }

HttpAnswer error_answer(const Error& e) {
  unsigned status = 400;
  if (e.code == "invalid_dataref_id" || e.code == "invalid_command_id" || e.code == "invalid_dataref_name" ||
      e.code == "invalid_command_name")
    status = 404;
  if (e.code == "dataref_is_readonly") status = 403;
  return json_answer(status, {{"error_code", e.code}, {"error_message", e.message}});
}

// The spec gives 403 for "Disable Incoming Traffic" without a body; this is the ErrorResponse
// shape every other error has, with its description as the message.
HttpAnswer forbidden_answer() {
  return json_answer(403, {{"error_code", "forbidden"},
                           {"error_message", "Incoming traffic is disabled in X-Plane Settings > Network"}});
}

// --- the protocol (no sockets, no locking: FakeWebApi::Impl holds its mutex around it) ------

struct Outgoing {
  std::uint64_t client = 0;
  std::string text;
  bool binary = false;
};
using Outbox = std::vector<Outgoing>;

bool is_dataref_message(const std::string& t) {
  return t == "dataref_subscribe_values" || t == "dataref_unsubscribe_values" || t == "dataref_set_values";
}
bool is_command_message(const std::string& t) {
  return t == "command_subscribe_is_active" || t == "command_unsubscribe_is_active" || t == "command_set_is_active";
}

class Protocol {
 public:
  explicit Protocol(const FakeWebApiOptions& o) : opt_(o), rng_(std::random_device{}()), forbidden_(o.forbidden) {}

  // -- the tables --
  void add_dataref(const std::string& name, FakeDataref d) {
    d.value = normalized(d.value_type, std::move(d.value));
    auto& slot = datarefs_[name];
    if (slot.id != 0) dataref_names_.erase(slot.id);
    slot.spec = std::move(d);
    slot.id = fresh_id();
    dataref_names_[slot.id] = name;
  }
  void add_command(const std::string& name, const std::string& description) {
    auto& slot = commands_[name];
    if (slot.id != 0) command_names_.erase(slot.id);
    slot.description = description;
    slot.id = fresh_id();
    command_names_[slot.id] = name;
  }
  std::optional<std::int64_t> dataref_id(const std::string& name) const {
    auto it = datarefs_.find(name);
    return it == datarefs_.end() ? std::nullopt : std::optional(it->second.id);
  }
  std::optional<std::int64_t> command_id(const std::string& name) const {
    auto it = commands_.find(name);
    return it == commands_.end() ? std::nullopt : std::optional(it->second.id);
  }
  void set_value(const std::string& name, DatarefValue v) {
    auto& d = dataref(name).spec;
    v = normalized(d.value_type, std::move(v));
    if (size_of(v) != size_of(d.value)) throw std::invalid_argument("an array keeps its size: " + name);
    d.value = std::move(v);
  }
  DatarefValue value(const std::string& name) { return dataref(name).spec.value; }

  bool command_active(const std::string& name) { return !command(name).holds.empty(); }
  std::size_t command_holders(const std::string& name) { return command(name).holds.size(); }
  const std::vector<CommandChange>& command_changes() const { return changes_; }

  std::size_t clients() const { return clients_.size(); }
  std::size_t dataref_subscribers(const std::string& name) {
    const auto id = dataref(name).id;
    return static_cast<std::size_t>(
        std::count_if(clients_.begin(), clients_.end(), [&](const auto& c) { return c.second.datarefs.count(id); }));
  }
  std::size_t command_subscribers(const std::string& name) {
    const auto id = command(name).id;
    return static_cast<std::size_t>(
        std::count_if(clients_.begin(), clients_.end(), [&](const auto& c) { return c.second.commands.count(id); }));
  }

  void set_forbidden(bool f) { forbidden_ = f; }
  std::uint64_t count(const std::string& kind) const {
    auto it = counts_.find(kind);
    return it == counts_.end() ? 0 : it->second;
  }
  const std::map<std::string, std::uint64_t>& counts() const { return counts_; }
  std::vector<std::string> received() const { return {received_.begin(), received_.end()}; }
  void corrupt(Corruption kind, int n) {
    for (int i = 0; i < n; ++i) corruptions_.push_back(kind);
  }

  // -- sessions --
  void open_client(std::uint64_t id, int version) { clients_[id].version = version; }

  void close_client(std::uint64_t id, Clock::time_point now, Outbox& pushes) {
    clients_.erase(id);  // first: a closed client is sent nothing
    for (auto& [name, c] : commands_) release(name, id, CommandCause::disconnect, now, pushes);
  }

  // restart(): every hold ends; then (once every connection is closed) every name a new id.
  void release_all(Clock::time_point now, Outbox& pushes) {
    for (auto& [name, c] : commands_) {
      std::vector<std::uint64_t> holders;
      for (const auto& [client, until] : c.holds) holders.push_back(client);
      for (auto client : holders) release(name, client, CommandCause::restart, now, pushes);
    }
  }
  void new_session() {
    clients_.clear();
    dataref_names_.clear();
    command_names_.clear();
    for (auto& [name, d] : datarefs_) dataref_names_[d.id = fresh_id()] = name;
    for (auto& [name, c] : commands_) command_names_[c.id = fresh_id()] = name;
  }

  HttpAnswer on_http(const Request& req, Clock::time_point now, Outbox& pushes) {
    const std::string_view target(req.target().data(), req.target().size());
    const auto q = target.find('?');
    const auto path = segments(target.substr(0, q));
    const Query query = parse_query(q == std::string_view::npos ? std::string_view() : target.substr(q + 1));
    const std::string kind = kind_of(req.method(), path, websocket::is_upgrade(req));
    ++counts_[kind];
    if (forbidden_) return forbidden_answer();
    return route(kind, path, query, req.body(), now, pushes);
  }

  Outbox on_message(std::uint64_t id, const std::string& text, Clock::time_point now) {
    remember(text);
    Outbox out, pushes;
    auto client = clients_.find(id);
    if (client == clients_.end()) return out;
    const json msg = json::parse(text, nullptr, false);
    json req_id;  // null: absent
    Error e;
    if (msg.is_discarded() || !msg.is_object()) {
      ++counts_["malformed"];
      e = bad_request("the message is not a JSON object");
    } else {
      if (msg.contains("req_id")) req_id = msg["req_id"];
      const std::string type = msg.contains("type") && msg["type"].is_string() ? msg["type"].get<std::string>() : "";
      e = dispatch(id, client->second, type, msg, now, pushes);
    }
    answer(out, id, req_id, e);
    out.insert(out.end(), pushes.begin(), pushes.end());  // the result first, then what it caused
    return out;
  }

  // One update period: every subscription's value if it changed since it was last sent (or was
  // never sent), one message per client.
  Outbox updates() {
    Outbox out;
    for (auto& [id, client] : clients_) {
      json data = json::object();
      for (auto& [dref, sub] : client.datarefs) {
        auto name = dataref_names_.find(dref);
        if (name == dataref_names_.end()) continue;
        json v = selected(datarefs_.at(name->second).spec, sub);
        if (sub.last && *sub.last == v) continue;
        data[std::to_string(dref)] = v;
        sub.last = std::move(v);
      }
      if (!data.empty()) out.push_back({id, json{{"type", "dataref_update_values"}, {"data", std::move(data)}}.dump()});
    }
    return out;
  }

  // Holds whose duration ran out end.
  void expire(Clock::time_point now, Outbox& pushes) {
    for (auto& [name, c] : commands_) {
      std::vector<std::uint64_t> due;
      for (const auto& [client, until] : c.holds)
        if (until && *until <= now) due.push_back(client);
      for (auto client : due) release(name, client, CommandCause::duration_elapsed, now, pushes);
    }
  }
  std::optional<Clock::time_point> next_expiry() const {
    std::optional<Clock::time_point> next;
    for (const auto& [name, c] : commands_)
      for (const auto& [client, until] : c.holds)
        if (until && (!next || *until < *next)) next = until;
    return next;
  }

 private:
  struct Dataref {
    FakeDataref spec;
    std::int64_t id = 0;
  };
  struct Command {
    std::string description;
    std::int64_t id = 0;
    std::map<std::uint64_t, std::optional<Clock::time_point>> holds;  // client -> until (none: until released)
  };
  // What a client subscribed to of one dataref: all of it, or some indices of an array
  // (`single`: one index given as a number, sent as that element alone).
  struct Subscription {
    std::optional<std::vector<std::size_t>> indices;
    bool single = false;
    std::optional<json> last;  // what was last sent
  };
  struct Client {
    int version = 0;  // N of the /api/vN it connected to
    std::map<std::int64_t, Subscription> datarefs;
    std::set<std::int64_t> commands;
  };

  Dataref& dataref(const std::string& name) {
    auto it = datarefs_.find(name);
    if (it == datarefs_.end()) throw std::out_of_range("no dataref " + name + " in the fake");
    return it->second;
  }
  Command& command(const std::string& name) {
    auto it = commands_.find(name);
    if (it == commands_.end()) throw std::out_of_range("no command " + name + " in the fake");
    return it->second;
  }
  Dataref* dataref_by_id(std::int64_t id) {
    auto it = dataref_names_.find(id);
    return it == dataref_names_.end() ? nullptr : &datarefs_.at(it->second);
  }
  const std::string* command_by_id(std::int64_t id) const {
    auto it = command_names_.find(id);
    return it == command_names_.end() ? nullptr : &it->second;
  }

  // Large ids like X-Plane's (40003472032), never one of an earlier session nor of the other
  // table, so a stale or mixed-up id is always refused.
  std::int64_t fresh_id() {
    std::uniform_int_distribution<std::int64_t> pick(10'000'000'000, 4'000'000'000'000);
    std::int64_t id = 0;
    do id = pick(rng_);
    while (!used_ids_.insert(id).second);
    return id;
  }

  void remember(const std::string& text) {
    received_.push_back(text);
    while (received_.size() > opt_.kept_messages) received_.pop_front();
  }

  // -- WebSocket requests --

  Error dispatch(std::uint64_t id, Client& c, const std::string& type, const json& msg, Clock::time_point now,
                 Outbox& pushes) {
    // v1 (12.1.1-12.1.3) has no commands: their messages are unknown there.
    const bool known = is_dataref_message(type) || (c.version >= 2 && is_command_message(type));
    ++counts_[type.empty() ? "malformed" : known ? type : "unknown_type"];
    if (type.empty()) return bad_request("the message has no type");
    if (!known) return {"unknown_type", ""};  // as the spec's example: a code, no message
    if (!msg.contains("req_id") || !msg["req_id"].is_number_integer()) return bad_request("req_id is not a number");
    if (!msg.contains("params") || !msg["params"].is_object()) return bad_request("params is not an object");
    const json& p = msg["params"];
    if (type == "dataref_subscribe_values") return subscribe_datarefs(c, p);
    if (type == "dataref_unsubscribe_values") return unsubscribe_datarefs(c, p);
    if (type == "dataref_set_values") return set_datarefs(p);
    if (type == "command_subscribe_is_active") return subscribe_commands(c, p);
    if (type == "command_unsubscribe_is_active") return unsubscribe_commands(c, p);
    return set_commands(id, p, now, pushes);
  }

  // The result of a request, unless the test asked for it to be broken.
  void answer(Outbox& out, std::uint64_t client, const json& req_id, const Error& e) {
    json r = {{"type", "result"}, {"success", e.ok()}};
    if (!req_id.is_null()) r["req_id"] = req_id;
    if (!e.ok()) {
      r["error_code"] = e.code;
      if (!e.message.empty()) r["error_message"] = e.message;
    }
    Outgoing o{client, r.dump(), false};
    if (!corruptions_.empty()) {
      const Corruption kind = corruptions_.front();
      corruptions_.pop_front();
      if (kind == Corruption::dropped) return;
      if (kind == Corruption::binary_frame) o.binary = true;
      if (kind == Corruption::not_json) o.text.resize(o.text.size() / 2);  // a JSON object cut short never parses
      if (kind == Corruption::unknown_req_id) {
        r["req_id"] = next_bogus_req_id_++;
        o.text = r.dump();
      }
    }
    out.push_back(std::move(o));
  }

  // Reads the `index` of a subscription item into `s` (none: the whole value).
  static Error select(const json& item, const FakeDataref& d, Subscription& s) {
    if (!item.contains("index")) return {};
    if (!is_array_type(d.value_type)) return not_an_array();
    const json& index = item["index"];
    if (!index.is_number_integer() && !index.is_array()) return bad_request("index is an integer or an array of them");
    s.single = index.is_number_integer();
    const json list = s.single ? json::array({index}) : index;
    if (list.empty()) return bad_request("index is an empty array");
    const auto size = static_cast<std::int64_t>(size_of(d.value));
    std::vector<std::size_t> picked;
    for (const auto& i : list) {
      if (!i.is_number_integer()) return bad_request("an index is an integer");
      const auto n = i.get<std::int64_t>();
      if (n < 0 || n >= size) return index_out_of_range();
      picked.push_back(static_cast<std::size_t>(n));
    }
    s.indices = std::move(picked);
    return {};
  }

  static json selected(const FakeDataref& d, const Subscription& s) {
    if (!s.indices) return value_json(d);
    const auto& a = std::get<std::vector<double>>(d.value);
    if (s.single) return element_json(d.value_type, a.at(s.indices->front()));
    json out = json::array();
    for (auto i : *s.indices) out.push_back(element_json(d.value_type, a.at(i)));
    return out;
  }

  // Every item is checked before any is applied: a refused request changes nothing.
  Error parse_dataref_items(const json& list, std::vector<std::pair<std::int64_t, Subscription>>& items) {
    if (!list.is_array()) return bad_request("params.datarefs is not an array");
    for (const auto& item : list) {
      const auto id = id_of(item);
      if (!id) return bad_request("a dataref without a numeric id");
      const Dataref* d = dataref_by_id(*id);
      if (!d) return invalid_dataref_id(std::to_string(*id));
      Subscription s;
      if (Error e = select(item, d->spec, s); !e.ok()) return e;
      items.emplace_back(*id, std::move(s));
    }
    return {};
  }

  Error subscribe_datarefs(Client& c, const json& p) {
    std::vector<std::pair<std::int64_t, Subscription>> items;
    if (Error e = parse_dataref_items(p.contains("datarefs") ? p["datarefs"] : json(), items); !e.ok()) return e;
    // A subscription asked again is replaced, and its value is sent at the next update.
    for (auto& [id, s] : items) c.datarefs[id] = std::move(s);
    return {};
  }

  Error unsubscribe_datarefs(Client& c, const json& p) {
    const json list = p.contains("datarefs") ? p["datarefs"] : json();
    if (list == "all") {
      c.datarefs.clear();
      return {};
    }
    std::vector<std::pair<std::int64_t, Subscription>> items;
    if (Error e = parse_dataref_items(list, items); !e.ok()) return e;
    for (const auto& [id, s] : items) unsubscribe(c, id, s);
    return {};
  }

  // Idempotent; with indices, only those stop (an array subscribed whole keeps the others).
  void unsubscribe(Client& c, std::int64_t id, const Subscription& what) {
    auto it = c.datarefs.find(id);
    if (it == c.datarefs.end()) return;
    if (!what.indices) {
      c.datarefs.erase(it);
      return;
    }
    Subscription& sub = it->second;
    std::vector<std::size_t> kept = sub.indices.value_or(std::vector<std::size_t>{});
    if (!sub.indices)
      for (std::size_t i = 0; i < size_of(dataref_by_id(id)->spec.value); ++i) kept.push_back(i);
    const auto before = kept;
    std::erase_if(kept, [&](std::size_t i) { return std::count(what.indices->begin(), what.indices->end(), i) > 0; });
    if (kept.empty()) {
      c.datarefs.erase(it);
    } else if (kept != before || !sub.indices) {
      sub.indices = std::move(kept);
      sub.single = false;
      sub.last.reset();  // its shape changed: sent again
    }
  }

  // The value `d` holds once `v` (at `index`, if given) is written; `mismatch_code` is the
  // WebSocket's or the REST API's name for data of the wrong shape.
  static Error written(const FakeDataref& d, const json& v, const json* index, const std::string& mismatch_code,
                       DatarefValue& out) {
    out = d.value;
    if (index) {
      if (!is_array_type(d.value_type)) return not_an_array();
      if (!index->is_number_integer()) return bad_request("index is an integer");
      auto& a = std::get<std::vector<double>>(out);
      const auto i = index->get<std::int64_t>();
      if (i < 0 || i >= static_cast<std::int64_t>(a.size())) return index_out_of_range();
      if (!v.is_number()) return mismatch(mismatch_code);
      a[static_cast<std::size_t>(i)] = as_type(d.value_type, v.get<double>());
      return {};
    }
    if (auto* bytes = std::get_if<Bytes>(&out)) {
      // X-Plane writes the bytes given from offset 0 (XPLMSetDatab); more than it holds is refused.
      const auto given = v.is_string() ? base64_decode(v.get<std::string>()) : std::nullopt;
      if (!given || given->size() > bytes->size()) return mismatch(mismatch_code);
      std::copy(given->begin(), given->end(), bytes->begin());
      return {};
    }
    if (auto* a = std::get_if<std::vector<double>>(&out)) {
      if (!v.is_array() || v.size() != a->size()) return mismatch(mismatch_code);
      for (std::size_t i = 0; i < a->size(); ++i) {
        if (!v[i].is_number()) return mismatch(mismatch_code);
        (*a)[i] = as_type(d.value_type, v[i].get<double>());
      }
      return {};
    }
    if (!v.is_number()) return mismatch(mismatch_code);
    out = as_type(d.value_type, v.get<double>());
    return {};
  }

  Error set_datarefs(const json& p) {
    const json list = p.contains("datarefs") ? p["datarefs"] : json();
    if (!list.is_array()) return bad_request("params.datarefs is not an array");
    std::vector<std::pair<Dataref*, DatarefValue>> writes;
    for (const auto& item : list) {
      const auto id = id_of(item);
      if (!id) return bad_request("a dataref without a numeric id");
      Dataref* d = dataref_by_id(*id);
      if (!d) return invalid_dataref_id(std::to_string(*id));
      if (!item.contains("value")) return bad_request("a dataref without a value");
      DatarefValue v;
      const json* index = item.contains("index") ? &item["index"] : nullptr;
      if (Error e = written(d->spec, item["value"], index, "insufficient_data", v); !e.ok()) return e;
      // The spec lists no code for this over the WebSocket; REST's is used.
      if (!d->spec.is_writable) return read_only();
      writes.emplace_back(d, std::move(v));
    }
    for (auto& [d, v] : writes) d->spec.value = std::move(v);
    return {};
  }

  Error parse_command_ids(const json& list, std::vector<std::int64_t>& ids) const {
    if (!list.is_array()) return bad_request("params.commands is not an array");
    for (const auto& item : list) {
      const auto id = id_of(item);
      if (!id) return bad_request("a command without a numeric id");
      if (!command_by_id(*id)) return invalid_command_id(std::to_string(*id));
      ids.push_back(*id);
    }
    return {};
  }

  Error subscribe_commands(Client& c, const json& p) {
    std::vector<std::int64_t> ids;
    if (Error e = parse_command_ids(p.contains("commands") ? p["commands"] : json(), ids); !e.ok()) return e;
    c.commands.insert(ids.begin(), ids.end());  // changes are pushed from now on (none at once)
    return {};
  }

  Error unsubscribe_commands(Client& c, const json& p) {
    const json list = p.contains("commands") ? p["commands"] : json();
    if (list == "all") {
      c.commands.clear();
      return {};
    }
    std::vector<std::int64_t> ids;
    if (Error e = parse_command_ids(list, ids); !e.ok()) return e;
    for (auto id : ids) c.commands.erase(id);
    return {};
  }

  struct Activation {
    std::string name;
    bool active = false;
    std::optional<double> duration;
  };

  Error set_commands(std::uint64_t client, const json& p, Clock::time_point now, Outbox& pushes) {
    const json list = p.contains("commands") ? p["commands"] : json();
    if (!list.is_array()) return bad_request("params.commands is not an array");
    std::vector<Activation> todo;
    for (const auto& item : list) {
      const auto id = id_of(item);
      if (!id) return bad_request("a command without a numeric id");
      const std::string* name = command_by_id(*id);
      if (!name) return invalid_command_id(std::to_string(*id));
      if (!item.contains("is_active") || !item["is_active"].is_boolean())
        return bad_request("is_active is not a boolean");
      Activation a{*name, item["is_active"].get<bool>(), std::nullopt};
      // A duration is only read with is_active true (the spec: only valid then).
      if (a.active && item.contains("duration")) {
        if (!item["duration"].is_number()) return bad_request("duration is not a number");
        a.duration = item["duration"].get<double>();
        if (!(*a.duration >= 0 && *a.duration <= opt_.max_duration)) return duration_out_of_range();
      }
      todo.push_back(std::move(a));
    }
    for (const auto& a : todo) hold(client, a.name, a.active, a.duration, now, pushes);
    return {};
  }

  // A client's hold begins (until released, or for `duration`) or ends; the command is active
  // while anyone holds it, and its subscribers hear when that changes.
  void hold(std::uint64_t client, const std::string& name, bool active, std::optional<double> duration,
            Clock::time_point now, Outbox& pushes) {
    Command& c = commands_.at(name);
    const bool was = !c.holds.empty();
    changes_.push_back({name, active, duration, now, client, CommandCause::request});
    if (!active) {
      c.holds.erase(client);
      notify(name, was, pushes);
      return;
    }
    std::optional<Clock::time_point> until;
    if (duration)
      until = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*duration));
    c.holds[client] = until;
    notify(name, was, pushes);
    if (duration && *duration == 0) release(name, client, CommandCause::duration_elapsed, now, pushes);
  }

  void release(const std::string& name, std::uint64_t client, CommandCause cause, Clock::time_point now,
               Outbox& pushes) {
    Command& c = commands_.at(name);
    const bool was = !c.holds.empty();
    if (c.holds.erase(client) == 0) return;
    changes_.push_back({name, false, std::nullopt, now, client, cause});
    notify(name, was, pushes);
  }

  void notify(const std::string& name, bool was, Outbox& pushes) {
    const Command& c = commands_.at(name);
    const bool now = !c.holds.empty();
    if (now == was) return;
    const std::string text =
        json{{"type", "command_update_is_active"}, {"data", {{std::to_string(c.id), now}}}}.dump();
    for (const auto& [id, client] : clients_)
      if (client.commands.count(c.id)) pushes.push_back({id, text, false});
  }

  // -- REST --

  bool has_capabilities() const {
    const auto& v = opt_.api_versions;
    return std::any_of(v.begin(), v.end(), [](const std::string& version) { return version != "v1"; });
  }
  // N of "vN" if the fake offers it, else 0.
  int offered_version(const std::string& seg) const {
    if (std::find(opt_.api_versions.begin(), opt_.api_versions.end(), seg) == opt_.api_versions.end()) return 0;
    const auto n = seg.size() > 1 && seg[0] == 'v' ? parse_int(std::string_view(seg).substr(1)) : std::nullopt;
    return n && *n > 0 && *n < 1000 ? static_cast<int>(*n) : 0;
  }

  HttpAnswer route(const std::string& kind, const std::vector<std::string>& path, const Query& query,
                   const std::string& body, Clock::time_point now, Outbox& pushes) {
    if (kind == "capabilities") {
      if (!has_capabilities()) return {};  // 12.1.1-12.1.3: Drogon's 404
      return json_answer(200, {{"api", {{"versions", opt_.api_versions}}},
                               {"x-plane", {{"version", opt_.xplane_version}}}});
    }
    if (kind == "http_other") return {};
    const int version = offered_version(path[1]);
    if (version == 0) return {};
    if (kind == "websocket") return {0, {}, {}, version};
    if (kind.find("command") != std::string::npos && version < 2) return {};  // commands came with v2
    if (kind == "datarefs") return list(query, "filter[name]", true);
    if (kind == "commands") return list(query, "filter[name]", false);
    if (kind == "datarefs_count") return json_answer(200, {{"data", datarefs_.size()}});
    if (kind == "commands_count") return json_answer(200, {{"data", commands_.size()}});
    if (kind == "dataref_value_get") return get_value(path[3], query);
    if (kind == "dataref_value_patch") return patch_value(path[3], query, body);
    return activate(path[3], body, now, pushes);
  }

  HttpAnswer list(const Query& query, const std::string& key, bool of_datarefs) const {
    json data = json::array();
    const auto names = all_of(query, key);
    auto record = [&](const std::string& name) -> json {
      if (of_datarefs) {
        const auto& d = datarefs_.at(name);
        return {{"id", d.id}, {"name", name}, {"value_type", d.spec.value_type}, {"is_writable", d.spec.is_writable}};
      }
      const auto& c = commands_.at(name);
      return {{"id", c.id}, {"name", name}, {"description", c.description}};
    };
    auto exists = [&](const std::string& n) { return of_datarefs ? datarefs_.count(n) > 0 : commands_.count(n) > 0; };
    if (names.empty()) {
      if (of_datarefs)
        for (const auto& [name, d] : datarefs_) data.push_back(record(name));
      else
        for (const auto& [name, c] : commands_) data.push_back(record(name));
    }
    for (const auto& name : names) {
      if (!exists(name))
        return error_answer(of_datarefs ? Error{"invalid_dataref_name", "Dataref name '" + name + "' doesn't exist"}
                                        : Error{"invalid_command_name", "Command name '" + name + "' doesn't exist"});
      data.push_back(record(name));
    }
    return json_answer(200, {{"data", std::move(data)}});
  }

  static std::optional<json> index_param(const Query& query) {
    for (const auto& [k, v] : query) {
      if (k != "index") continue;
      const json j = json::parse(v, nullptr, false);
      return j.is_discarded() ? json(v) : j;
    }
    return std::nullopt;
  }

  HttpAnswer get_value(const std::string& id_text, const Query& query) {
    const auto id = parse_int(id_text);
    const Dataref* d = id ? dataref_by_id(*id) : nullptr;
    if (!d) return error_answer(invalid_dataref_id(id_text));
    const auto index = index_param(query);
    if (!index) return json_answer(200, {{"data", value_json(d->spec)}});
    Subscription s;
    if (Error e = select(json{{"index", *index}}, d->spec, s); !e.ok()) return error_answer(e);
    if (!s.single) return error_answer(bad_request("index is one integer"));
    return json_answer(200, {{"data", selected(d->spec, s)}});
  }

  HttpAnswer patch_value(const std::string& id_text, const Query& query, const std::string& body) {
    const auto id = parse_int(id_text);
    Dataref* d = id ? dataref_by_id(*id) : nullptr;
    if (!d) return error_answer(invalid_dataref_id(id_text));
    const json j = json::parse(body, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("data"))
      return error_answer({"invalid_body", "The request body is not valid JSON"});
    if (!d->spec.is_writable) return error_answer(read_only());
    const auto index = index_param(query);
    DatarefValue v;
    if (Error e = written(d->spec, j["data"], index ? &*index : nullptr, "incompatible_data", v); !e.ok())
      return error_answer(e);
    d->spec.value = std::move(v);
    return json_answer(200, nullptr);
  }

  // POST /command/{id}/activate: held by "client 0" for the duration (0: pressed and released).
  HttpAnswer activate(const std::string& id_text, const std::string& body, Clock::time_point now, Outbox& pushes) {
    const auto id = parse_int(id_text);
    const std::string* name = id ? command_by_id(*id) : nullptr;
    if (!name) return error_answer(invalid_command_id(id_text));
    const json j = json::parse(body, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return error_answer({"invalid_body", "The request body is not valid JSON"});
    if (!j.contains("duration")) return error_answer({"duration_missing", "Duration parameter is missing"});
    const double duration = j["duration"].is_number() ? j["duration"].get<double>() : -1;
    if (!(duration >= 0 && duration <= kRestMaxDuration)) return error_answer(duration_out_of_range());
    hold(0, *name, true, duration, now, pushes);
    return json_answer(200, nullptr);
  }

  FakeWebApiOptions opt_;
  std::mt19937_64 rng_;
  std::set<std::int64_t> used_ids_;
  std::map<std::string, Dataref> datarefs_;
  std::map<std::int64_t, std::string> dataref_names_;  // this session's ids
  std::map<std::string, Command> commands_;
  std::map<std::int64_t, std::string> command_names_;
  std::map<std::uint64_t, Client> clients_;  // open WebSockets
  std::vector<CommandChange> changes_;
  std::map<std::string, std::uint64_t> counts_;
  std::deque<std::string> received_;
  std::deque<Corruption> corruptions_;
  std::int64_t next_bogus_req_id_ = 987'654'321'000;
  bool forbidden_ = false;
};

}  // namespace

// --- sockets: one io_context, one thread; sessions live on it only --------------------------

class FakeWebApi::Impl {
 public:
  explicit Impl(FakeWebApiOptions o)
      : opt_(std::move(o)),
        proto_(opt_),
        work_(asio::make_work_guard(io_)),
        // SO_REUSEADDR (the default): a new fake takes an old one's port despite its TIME_WAITs.
        acceptor_(io_, tcp::endpoint(asio::ip::address_v4::loopback(), opt_.port)),
        update_timer_(io_),
        expiry_timer_(io_) {
    port_ = acceptor_.local_endpoint().port();
    accept();
    next_update_ = Clock::now();
    tick();
    thread_ = std::thread([this] { io_.run(); });
  }

  ~Impl() {
    asio::post(io_, [this] {
      // A handler that completed before the cancels below still runs with success: the flag
      // keeps it from re-arming, so run() can return.
      stopping_ = true;
      error_code ignored;
      acceptor_.close(ignored);
      update_timer_.cancel();
      close_connections();
      expiry_timer_.cancel();  // after: the closes released holds (a REST one may remain)
      work_.reset();
    });
    thread_.join();
  }

  std::uint16_t port() const { return port_; }

  template <class F>
  auto locked(F f) const {
    std::lock_guard lk(mu_);
    return f(proto_);
  }
  template <class F>
  auto locked(F f) {
    std::lock_guard lk(mu_);
    return f(proto_);
  }

  void drop_connections() { on_io([this] { close_connections(); }); }

  void restart() {
    on_io([this] {
      Outbox ignored;  // nobody hears: every connection closes
      locked([&](Protocol& p) { p.release_all(Clock::now(), ignored); });
      close_connections();
      locked([](Protocol& p) { p.new_session(); });
      arm_expiry();
    });
  }

  void pause_updates(bool paused) { paused_ = paused; }

  void send_raw(const std::string& text) {
    on_io([&] {
      Outbox out;
      for (const auto& [id, session] : ws_) out.push_back({id, text, false});
      deliver(out);
    });
  }

 private:
  class HttpSession;
  class WsSession;

  // Runs `f` on the fake's thread and returns once it has run (the test then sees its effect).
  template <class F>
  void on_io(F f) {
    if (io_.get_executor().running_in_this_thread()) return f();
    std::promise<void> done;
    asio::post(io_, [&] {
      f();
      done.set_value();
    });
    done.get_future().wait();
  }

  void accept() {
    acceptor_.async_accept([this](const error_code& ec, tcp::socket socket) {
      if (stopping_ || ec == asio::error::operation_aborted) return;
      if (!ec) start_http(std::move(socket));
      accept();
    });
  }

  // Fixed update times (not "a period after the last one ended"), unless far behind.
  void tick() {
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(std::max(opt_.update_period, 0.001)));
    const auto now = Clock::now();
    next_update_ = next_update_ + period < now - 4 * period ? now + period : next_update_ + period;
    update_timer_.expires_at(next_update_);
    update_timer_.async_wait([this](const error_code& ec) {
      if (ec || stopping_) return;
      if (!paused_) deliver(locked([](Protocol& p) { return p.updates(); }));
      tick();
    });
  }

  // The timer waits for the earliest hold with a duration.
  void arm_expiry() {
    if (stopping_) return;
    const auto next = locked([](Protocol& p) { return p.next_expiry(); });
    if (next == armed_for_) return;
    armed_for_ = next;
    if (!next) {
      expiry_timer_.cancel();
      return;
    }
    expiry_timer_.expires_at(*next);
    expiry_timer_.async_wait([this](const error_code& ec) {
      if (ec || stopping_) return;
      armed_for_.reset();
      Outbox out;
      locked([&](Protocol& p) { p.expire(Clock::now(), out); });
      deliver(out);
      arm_expiry();
    });
  }

  void start_http(tcp::socket socket);
  void start_ws(tcp::socket socket, Request upgrade, int version);
  void close_connections();
  void deliver(const Outbox& out);

  // From the sessions (the fake's thread).
  HttpAnswer on_http(const Request& req) {
    Outbox pushes;
    HttpAnswer a = locked([&](Protocol& p) { return p.on_http(req, Clock::now(), pushes); });
    deliver(pushes);
    arm_expiry();
    return a;
  }
  void ws_opened(std::uint64_t id, int version) {
    locked([&](Protocol& p) { p.open_client(id, version); });
  }
  void ws_message(std::uint64_t id, const std::string& text) {
    deliver(locked([&](Protocol& p) { return p.on_message(id, text, Clock::now()); }));
    arm_expiry();
  }
  void ws_closed(std::uint64_t id, bool was_open) {
    ws_.erase(id);
    if (!was_open) return;
    Outbox pushes;
    locked([&](Protocol& p) { p.close_client(id, Clock::now(), pushes); });
    deliver(pushes);
    arm_expiry();
  }

  FakeWebApiOptions opt_;
  mutable std::mutex mu_;  // guards proto_: the test thread reads and sets it
  Protocol proto_;

  asio::io_context io_;
  asio::executor_work_guard<asio::io_context::executor_type> work_;
  tcp::acceptor acceptor_;
  std::uint16_t port_ = 0;
  asio::steady_timer update_timer_;
  asio::steady_timer expiry_timer_;
  // The fake's thread only:
  Clock::time_point next_update_{};
  std::optional<Clock::time_point> armed_for_;
  std::map<std::uint64_t, std::weak_ptr<WsSession>> ws_;  // by client id, upgrading or open
  std::vector<std::weak_ptr<HttpSession>> http_;
  std::uint64_t next_client_ = 1;
  bool stopping_ = false;

  std::atomic<bool> paused_{false};
  std::thread thread_;
};

class FakeWebApi::Impl::HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(Impl& impl, tcp::socket socket) : impl_(impl), socket_(std::move(socket)) {}

  void run() { read(); }

  void abort() {
    closed_ = true;
    error_code ignored;
    socket_.shutdown(tcp::socket::shutdown_both, ignored);
    socket_.close(ignored);
  }

 private:
  void read() {
    parser_.emplace();
    parser_->body_limit(kBodyLimit);
    http::async_read(socket_, buffer_, *parser_,
                     [self = shared_from_this()](const beast::error_code& ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(const beast::error_code& ec) {
    if (ec || closed_ || impl_.stopping_) return abort();
    Request req = parser_->release();
    HttpAnswer a = impl_.on_http(req);
    if (a.upgrade_version > 0) {
      closed_ = true;  // the socket is the WebSocket's now
      impl_.start_ws(std::move(socket_), std::move(req), a.upgrade_version);
      return;
    }
    auto res = std::make_shared<Response>(static_cast<http::status>(a.status), req.version());
    res->set(http::field::content_type, a.content_type);
    res->keep_alive(req.keep_alive());
    res->body() = std::move(a.body);
    res->prepare_payload();
    http::async_write(socket_, *res, [self = shared_from_this(), res](const beast::error_code& ec, std::size_t) {
      if (ec || !res->keep_alive() || self->closed_) return self->abort();
      self->read();
    });
  }

  Impl& impl_;
  tcp::socket socket_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  bool closed_ = false;
};

class FakeWebApi::Impl::WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(Impl& impl, tcp::socket socket, std::uint64_t id, int version)
      : impl_(impl), ws_(std::move(socket)), id_(id), version_(version) {}

  void run(Request upgrade) {
    auto req = std::make_shared<Request>(std::move(upgrade));
    ws_.async_accept(*req, [self = shared_from_this(), req](const beast::error_code& ec) {
      if (ec || self->closed_) return self->abort();
      self->open_ = true;
      self->impl_.ws_opened(self->id_, self->version_);
      self->read();
    });
  }

  void send(std::string text, bool binary) {
    if (!open_ || closed_) return;
    if (queue_.size() >= kMaxQueuedFrames) return abort();  // it stopped reading
    queue_.push_back({std::move(text), binary});
    write_next();
  }

  // The TCP connection ends without a close frame; whatever the client held is released now.
  void abort() {
    if (closed_) return;
    closed_ = true;
    error_code ignored;
    auto& socket = beast::get_lowest_layer(ws_).socket();
    socket.shutdown(tcp::socket::shutdown_both, ignored);
    socket.close(ignored);
    const bool was_open = open_;
    open_ = false;
    impl_.ws_closed(id_, was_open);
  }

 private:
  struct Frame {
    std::string text;
    bool binary = false;
  };

  void read() {
    ws_.async_read(in_, [self = shared_from_this()](const beast::error_code& ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(const beast::error_code& ec) {
    if (ec || closed_) return abort();  // a close frame too: Beast has answered it
    const std::string text = beast::buffers_to_string(in_.data());
    in_.consume(in_.size());
    impl_.ws_message(id_, text);
    if (!closed_) read();
  }

  void write_next() {
    if (writing_ || closed_ || queue_.empty()) return;
    auto next = std::make_shared<Frame>(std::move(queue_.front()));
    queue_.pop_front();
    writing_ = true;
    ws_.binary(next->binary);
    auto done = [self = shared_from_this(), next](const beast::error_code& ec, std::size_t) {
      self->writing_ = false;
      if (ec) return self->abort();
      self->write_next();
    };
    ws_.async_write(asio::buffer(next->text), std::move(done));
  }

  Impl& impl_;
  websocket::stream<beast::tcp_stream> ws_;
  std::uint64_t id_;
  int version_;
  beast::flat_buffer in_;
  std::deque<Frame> queue_;
  bool open_ = false, closed_ = false, writing_ = false;
};

void FakeWebApi::Impl::start_http(tcp::socket socket) {
  std::erase_if(http_, [](const auto& w) { return w.expired(); });
  auto session = std::make_shared<HttpSession>(*this, std::move(socket));
  http_.push_back(session);
  session->run();
}

void FakeWebApi::Impl::start_ws(tcp::socket socket, Request upgrade, int version) {
  const std::uint64_t id = next_client_++;
  auto session = std::make_shared<WsSession>(*this, std::move(socket), id, version);
  ws_[id] = session;
  session->run(std::move(upgrade));
}

void FakeWebApi::Impl::close_connections() {
  // Copies: a session that closes leaves ws_ at once.
  std::vector<std::shared_ptr<WsSession>> ws;
  for (const auto& [id, w] : ws_)
    if (auto s = w.lock()) ws.push_back(std::move(s));
  for (const auto& s : ws) s->abort();
  ws_.clear();
  auto http = std::move(http_);
  http_.clear();
  for (const auto& w : http)
    if (auto s = w.lock()) s->abort();
}

void FakeWebApi::Impl::deliver(const Outbox& out) {
  for (const auto& o : out) {
    auto it = ws_.find(o.client);
    if (it == ws_.end()) continue;
    if (auto s = it->second.lock()) s->send(o.text, o.binary);  // may close it (and erase `it`)
  }
}

FakeWebApi::FakeWebApi(FakeWebApiOptions o) : impl_(std::make_unique<Impl>(std::move(o))) {}
FakeWebApi::~FakeWebApi() = default;
std::uint16_t FakeWebApi::port() const { return impl_->port(); }

void FakeWebApi::add_dataref(const std::string& name, FakeDataref d) {
  impl_->locked([&](Protocol& p) { p.add_dataref(name, std::move(d)); });
}
void FakeWebApi::add_command(const std::string& name, const std::string& description) {
  impl_->locked([&](Protocol& p) { p.add_command(name, description); });
}
std::optional<std::int64_t> FakeWebApi::dataref_id(const std::string& name) const {
  return impl_->locked([&](const Protocol& p) { return p.dataref_id(name); });
}
std::optional<std::int64_t> FakeWebApi::command_id(const std::string& name) const {
  return impl_->locked([&](const Protocol& p) { return p.command_id(name); });
}
void FakeWebApi::set_value(const std::string& name, DatarefValue v) {
  impl_->locked([&](Protocol& p) { p.set_value(name, std::move(v)); });
}
DatarefValue FakeWebApi::value(const std::string& name) const {
  return impl_->locked([&](Protocol& p) { return p.value(name); });
}
bool FakeWebApi::command_active(const std::string& name) const {
  return impl_->locked([&](Protocol& p) { return p.command_active(name); });
}
std::size_t FakeWebApi::command_holders(const std::string& name) const {
  return impl_->locked([&](Protocol& p) { return p.command_holders(name); });
}
std::vector<CommandChange> FakeWebApi::command_changes() const {
  return impl_->locked([](const Protocol& p) { return p.command_changes(); });
}
std::size_t FakeWebApi::websocket_clients() const {
  return impl_->locked([](const Protocol& p) { return p.clients(); });
}
std::size_t FakeWebApi::dataref_subscribers(const std::string& name) const {
  return impl_->locked([&](Protocol& p) { return p.dataref_subscribers(name); });
}
std::size_t FakeWebApi::command_subscribers(const std::string& name) const {
  return impl_->locked([&](Protocol& p) { return p.command_subscribers(name); });
}
void FakeWebApi::drop_connections() { impl_->drop_connections(); }
void FakeWebApi::restart() { impl_->restart(); }
void FakeWebApi::set_forbidden(bool f) {
  impl_->locked([&](Protocol& p) { p.set_forbidden(f); });
}
void FakeWebApi::pause_updates(bool paused) { impl_->pause_updates(paused); }
std::uint64_t FakeWebApi::request_count(const std::string& kind) const {
  return impl_->locked([&](const Protocol& p) { return p.count(kind); });
}
std::map<std::string, std::uint64_t> FakeWebApi::request_counts() const {
  return impl_->locked([](const Protocol& p) { return p.counts(); });
}
std::vector<std::string> FakeWebApi::received_messages() const {
  return impl_->locked([](const Protocol& p) { return p.received(); });
}
void FakeWebApi::corrupt_results(Corruption kind, int count) {
  impl_->locked([&](Protocol& p) { p.corrupt(kind, count); });
}
void FakeWebApi::send_raw(const std::string& text) { impl_->send_raw(text); }

}  // namespace pb::xplane::web::testing
