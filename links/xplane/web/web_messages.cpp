#include "links/xplane/web/web_messages.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace pb::xplane::web {

using nlohmann::json;

namespace {

std::optional<json> parse_json(std::string_view body, std::string* why) {
  auto j = json::parse(body, nullptr, false);
  if (j.is_discarded()) {
    if (why) *why = "not JSON";
    return std::nullopt;
  }
  return j;
}

template <class T>
std::optional<T> fail(std::string* why, const std::string& what) {
  if (why) *why = what;
  return std::nullopt;
}

// Ids are JSON integers (int64; X-Plane's exceed 32 bits).
std::optional<std::int64_t> id_of(const json& j) {
  if (j.is_number_integer()) return j.get<std::int64_t>();
  if (j.is_number_unsigned() && j.get<std::uint64_t>() <= static_cast<std::uint64_t>(INT64_MAX))
    return static_cast<std::int64_t>(j.get<std::uint64_t>());
  return std::nullopt;
}

std::optional<std::int64_t> key_id(const std::string& key) {
  if (key.empty() || key.size() > 19) return std::nullopt;
  std::int64_t v = 0;
  for (char c : key) {
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + (c - '0');
  }
  return v;
}

std::optional<Value> value_of(const json& j) {
  if (j.is_number()) {
    const double v = j.get<double>();
    if (!std::isfinite(v)) return std::nullopt;
    return Value(v);
  }
  if (j.is_string()) {
    auto bytes = decode_base64(j.get<std::string>());
    if (!bytes) return std::nullopt;
    return Value(std::move(*bytes));
  }
  if (j.is_array()) {
    std::vector<double> out;
    for (const auto& e : j) {
      if (!e.is_number()) return std::nullopt;
      out.push_back(e.get<double>());
    }
    return Value(std::move(out));
  }
  return std::nullopt;
}

std::string percent(std::string_view s) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

}  // namespace

std::optional<Capabilities> parse_capabilities(std::string_view body, std::string* why) {
  auto j = parse_json(body, why);
  if (!j) return std::nullopt;
  if (!j->is_object() || !j->contains("api") || !(*j)["api"].is_object() || !(*j)["api"].contains("versions") ||
      !(*j)["api"]["versions"].is_array())
    return fail<Capabilities>(why, "no api.versions list");
  Capabilities c;
  for (const auto& v : (*j)["api"]["versions"]) {
    if (!v.is_string()) continue;
    const auto s = v.get<std::string>();
    if (s.size() < 2 || s[0] != 'v') continue;
    const auto n = key_id(s.substr(1));
    if (n && *n > 0 && *n < 1000) c.versions.push_back(static_cast<int>(*n));
  }
  std::sort(c.versions.begin(), c.versions.end());
  if (c.versions.empty()) return fail<Capabilities>(why, "api.versions names no version");
  if (j->contains("x-plane") && (*j)["x-plane"].is_object() && (*j)["x-plane"].value("version", json()).is_string())
    c.xplane_version = (*j)["x-plane"]["version"].get<std::string>();
  return c;
}

std::optional<std::vector<Found>> parse_lookup(std::string_view body, std::string* why) {
  auto j = parse_json(body, why);
  if (!j) return std::nullopt;
  if (!j->is_object() || !j->contains("data") || !(*j)["data"].is_array()) return fail<std::vector<Found>>(why, "no data list");
  std::vector<Found> out;
  for (const auto& e : (*j)["data"]) {
    if (!e.is_object() || !e.contains("id") || !e.contains("name") || !e["name"].is_string()) continue;
    auto id = id_of(e["id"]);
    if (!id) continue;
    Found f{e["name"].get<std::string>(), *id, {}};
    if (e.contains("value_type") && e["value_type"].is_string()) f.value_type = e["value_type"].get<std::string>();
    out.push_back(std::move(f));
  }
  return out;
}

std::string lookup_query(const std::vector<std::string>& names) {
  std::string q;
  for (const auto& n : names) q += (q.empty() ? "" : "&") + std::string("filter%5Bname%5D=") + percent(n);
  return q;
}

std::optional<ErrorBody> parse_error(std::string_view body) {
  auto j = json::parse(body, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  ErrorBody e;
  if (j.contains("error_code") && j["error_code"].is_string()) e.code = j["error_code"].get<std::string>();
  if (j.contains("error_message") && j["error_message"].is_string()) e.message = j["error_message"].get<std::string>();
  if (e.code.empty() && e.message.empty()) return std::nullopt;
  return e;
}

std::string subscribe_message(std::uint64_t req_id, const std::vector<std::int64_t>& dataref_ids) {
  json list = json::array();
  for (auto id : dataref_ids) list.push_back({{"id", id}});
  return json{{"req_id", req_id}, {"type", "dataref_subscribe_values"}, {"params", {{"datarefs", list}}}}.dump();
}

std::string unsubscribe_all_message(std::uint64_t req_id) {
  return json{{"req_id", req_id}, {"type", "dataref_unsubscribe_values"}, {"params", {{"datarefs", "all"}}}}.dump();
}

std::string set_command_message(std::uint64_t req_id, std::int64_t command_id, bool active) {
  return json{{"req_id", req_id},
              {"type", "command_set_is_active"},
              {"params", {{"commands", json::array({{{"id", command_id}, {"is_active", active}}})}}}}
      .dump();
}

std::optional<Incoming> parse_incoming(std::string_view text, std::string* why) {
  auto j = parse_json(text, why);
  if (!j) return std::nullopt;
  if (!j->is_object() || !j->contains("type") || !(*j)["type"].is_string()) return fail<Incoming>(why, "no type");
  const auto type = (*j)["type"].get<std::string>();
  if (type == "result") {
    Result r;
    if (j->contains("req_id")) {
      auto id = id_of((*j)["req_id"]);
      if (!id || *id < 0) return fail<Incoming>(why, "a result whose req_id is not a number");
      r.req_id = static_cast<std::uint64_t>(*id);
    }
    if (!j->contains("success") || !(*j)["success"].is_boolean()) return fail<Incoming>(why, "a result without success");
    r.success = (*j)["success"].get<bool>();
    if (j->contains("error_code") && (*j)["error_code"].is_string()) r.error_code = (*j)["error_code"].get<std::string>();
    if (j->contains("error_message") && (*j)["error_message"].is_string())
      r.error_message = (*j)["error_message"].get<std::string>();
    return Incoming(std::move(r));
  }
  if (!j->contains("data") || !(*j)["data"].is_object()) return fail<Incoming>(why, type + " without a data object");
  if (type == "dataref_update_values") {
    Update u;
    for (const auto& [key, v] : (*j)["data"].items()) {
      auto id = key_id(key);
      auto value = value_of(v);
      if (!id || !value) return fail<Incoming>(why, "dataref_update_values: '" + key + "' is not an id with a value");
      u.values.emplace(*id, std::move(*value));
    }
    return Incoming(std::move(u));
  }
  if (type == "command_update_is_active") {
    CommandUpdate c;
    for (const auto& [key, v] : (*j)["data"].items()) {
      auto id = key_id(key);
      if (!id || !v.is_boolean()) return fail<Incoming>(why, "command_update_is_active: '" + key + "' is not an id");
      c.active.emplace(*id, v.get<bool>());
    }
    return Incoming(std::move(c));
  }
  return fail<Incoming>(why, "unknown message type '" + type + "'");
}

// Hand-written: Boost.Beast's base64 is in its detail namespace (not an API), and a data
// dataref is a few dozen bytes.
std::optional<std::string> decode_base64(std::string_view text) {
  auto digit = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  if (text.size() % 4 != 0) return std::nullopt;
  std::string out;
  for (std::size_t i = 0; i < text.size(); i += 4) {
    int v[4];
    int pad = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = text[i + k];
      if (c == '=' && i + 4 == text.size() && k >= 2) {
        v[k] = 0;
        ++pad;
      } else if (pad > 0 || (v[k] = digit(c)) < 0) {
        return std::nullopt;
      }
    }
    const std::uint32_t n = (v[0] << 18) | (v[1] << 12) | (v[2] << 6) | v[3];
    out += static_cast<char>((n >> 16) & 0xff);
    if (pad < 2) out += static_cast<char>((n >> 8) & 0xff);
    if (pad < 1) out += static_cast<char>(n & 0xff);
  }
  return out;
}

std::string text_of(std::string_view bytes) { return std::string(bytes.substr(0, bytes.find('\0'))); }

}  // namespace pb::xplane::web
