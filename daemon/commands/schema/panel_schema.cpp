// Writing the key tables out: JSON Schema for editors (yaml-language-server), Markdown for the
// README. Nothing here decides what a key means; it only renders the tables.
#include "daemon/commands/schema/panel_schema.hpp"

#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "config/panel_keys.hpp"
#include "daemon/families/families.hpp"
#include "links/mqtt/share_config.hpp"
#include "links/xplane/udp/xplane_config.hpp"
#include "io/number_text.hpp"

namespace pb::daemon {

namespace {

using config::KeySpec;
using config::KeyTable;
using config::KeyType;
using Json = nlohmann::ordered_json;

// Tables a key names by id because their reader lives in another room (sim.xplane, share.mqtt).
const KeyTable* table_by_id(std::string_view id) {
  if (id == "xplane") return &xplane::xplane_keys();
  if (id == "share_mqtt") return &mqtt::share_mqtt_keys();
  throw std::logic_error("panelbridge bug: no key table with id '" + std::string(id) + "'");
}

const KeyTable* sub_of(const KeySpec& k) { return k.sub ? k.sub : k.sub_id.empty() ? nullptr : table_by_id(k.sub_id); }

Json parse(std::string_view text, std::string_view where) {
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::logic_error("panelbridge bug: the schema text of " + std::string(where) + " is not JSON: " + e.what());
  }
}

Json ref(std::string_view id) { return Json{{"$ref", "#/definitions/" + std::string(id)}}; }

std::string doc_with_default(const KeySpec& k) {
  std::string d(k.doc);
  if (!k.default_text.empty()) d += " (default " + std::string(k.default_text) + ")";
  return d;
}

Json value_schema(const KeySpec& k, std::string_view table_id) {
  Json v;
  const std::string where = std::string(table_id) + "." + std::string(k.name);
  switch (k.type) {
    case KeyType::number:
    case KeyType::integer:
      v["type"] = k.type == KeyType::number ? "number" : "integer";
      if (k.min) v["minimum"] = *k.min;
      if (k.max) v["maximum"] = *k.max;
      break;
    case KeyType::string: v["type"] = "string"; break;
    case KeyType::boolean: v["allOf"] = Json::array({ref("boolean")}); break;
    case KeyType::choice: {
      Json e = Json::array();
      for (auto o : k.options) e.push_back(std::string(o));
      v["enum"] = e;
      break;
    }
    case KeyType::points:
      v["allOf"] = Json::array({ref("points")});
      v["minItems"] = k.min_points;
      break;
    case KeyType::table: v["allOf"] = Json::array({ref(sub_of(k)->id)}); break;
    case KeyType::table_map:
      v["type"] = "object";
      v["additionalProperties"] = ref(sub_of(k)->id);
      break;
    case KeyType::table_list:
      v["type"] = "array";
      v["items"] = ref(sub_of(k)->id);
      break;
    case KeyType::custom:
      v = parse(k.schema, where);
      if (v.contains("$ref") && v.size() == 1) v = Json{{"allOf", Json::array({v})}};
      break;
  }
  if (k.type != KeyType::custom && !k.schema.empty()) {
    const Json extra = parse(k.schema, where);
    for (const auto& [key, val] : extra.items()) v[key] = val;
  }
  v["description"] = doc_with_default(k);
  return v;
}

Json object_schema(const KeyTable& t) {
  Json o;
  o["type"] = "object";
  o["additionalProperties"] = false;
  if (!t.doc.empty()) o["description"] = std::string(t.doc);
  Json required = Json::array();
  Json props = Json::object();
  if (!t.family.empty()) {
    required.push_back("driver");
    props["driver"] = Json{{"const", std::string(t.family)}, {"description", "the driver family"}};
  }
  for (const auto& k : t.keys) {
    if (k.required) required.push_back(std::string(k.name));
    props[std::string(k.name)] = value_schema(k, t.id);
  }
  if (!required.empty()) o["required"] = required;
  o["properties"] = props;
  if (!t.extra_schema.empty()) {
    const Json extra = parse(t.extra_schema, t.id);
    for (const auto& [key, val] : extra.items()) o[key] = val;
  }
  if (t.short_form.empty()) return o;
  Json either;
  if (!t.doc.empty()) either["description"] = std::string(t.doc);
  either["oneOf"] = Json::array({parse(t.short_form, t.id), o});
  return either;
}

// DFS from `t`: the tables under it with their paths.
void place(const KeyTable& t, const std::string& path, std::vector<PlacedTable>& out, std::set<const KeyTable*>& seen) {
  if (!seen.insert(&t).second) return;
  out.push_back({&t, path});
  const std::string prefix = path.empty() ? "" : path + ".";
  for (const auto& k : t.keys) {
    const KeyTable* sub = sub_of(k);
    if (!sub) continue;
    const std::string key(k.name);
    if (k.type == KeyType::table_map) place(*sub, prefix + key + ".NAME", out, seen);
    else if (k.type == KeyType::table_list) place(*sub, prefix + key + "[]", out, seen);
    else place(*sub, prefix + key, out, seen);
  }
}

}  // namespace

std::vector<PlacedTable> every_key_table() {
  std::vector<PlacedTable> out;
  std::set<const KeyTable*> seen;
  place(config::panel_keys(), "", out, seen);
  const std::vector<std::pair<const KeyTable*, std::string>> kinds = {
      {&config::axis_input_keys(), "inputs[] (an axis)"},
      {&config::switch_input_keys(), "inputs[] (a switch: mode momentary or toggle)"},
      {&config::hysteresis_input_keys(), "inputs[] (mode: hysteresis)"},
      {&config::multi_input_keys(), "inputs[] (a multi-position switch: positions)"},
      {&config::encoder_input_keys(), "inputs[] (an encoder)"},
      {&config::command_input_keys(), "inputs[] (a command button)"},
      {&config::anim_animation_keys(), "animations.NAME (a snippet: anim)"},
      {&config::obj_animation_keys(), "animations.NAME (a block of an .obj file: obj)"},
      {&config::output_keys(), "outputs[]"},
      {&config::text_output_keys(), "outputs[] (a text: format)"},
  };
  for (const auto& [t, path] : kinds) place(*t, path, out, seen);
  for (const auto& f : driver_families())
    if (f.keys) place(*f.keys, "devices.NAME (driver: " + f.name + ")", out, seen);
  // Tables reached only from a family's path keep the family's name in theirs.
  return out;
}

std::string panel_schema_json() {
  const auto tables = every_key_table();
  Json root = object_schema(config::panel_keys());
  Json top;
  top["$schema"] = "http://json-schema.org/draft-07/schema#";
  top["$id"] = "https://panelbridge.invalid/panel.schema.json";
  top["title"] = "panelbridge panel file";
  top["$comment"] = "Generated by `panelbridge schema` from the readers' key tables; do not edit.";
  for (const auto& [k, v] : root.items()) top[k] = v;
  Json defs = Json::object();
  for (const auto& [id, text] : config::shared_schema_definitions()) defs[std::string(id)] = parse(text, id);
  // The device: its driver picks the family's definition.
  Json device;
  device["type"] = "object";
  device["description"] = "a device: driver: FAMILY and that family's keys";
  device["required"] = Json::array({"driver"});
  Json names = Json::array();
  for (const auto& f : driver_families()) names.push_back(f.name);
  device["properties"] = Json{{"driver", Json{{"enum", names}, {"description", "the driver family"}}}};
  Json branches = Json::array();
  for (const auto& f : driver_families()) {
    if (!f.keys) continue;
    Json cond = Json{{"properties", Json{{"driver", Json{{"const", f.name}}}}}, {"required", Json::array({"driver"})}};
    branches.push_back(Json{{"if", cond}, {"then", ref(f.keys->id)}});
  }
  device["allOf"] = branches;
  defs["device"] = device;
  for (const auto& p : tables)
    if (p.table != &config::panel_keys()) defs[std::string(p.table->id)] = object_schema(*p.table);
  top["definitions"] = defs;
  return top.dump(2) + "\n";
}

namespace {

std::string range_text(const KeySpec& k) {
  if (k.min && k.max) return " " + rounded_text(*k.min) + ".." + rounded_text(*k.max);
  if (k.min) return " >= " + rounded_text(*k.min);
  if (k.max) return " <= " + rounded_text(*k.max);
  return "";
}

// A custom key's type in a word or two, from its schema.
std::string schema_type(const Json& s) {
  auto word = [](const std::string& t) { return t == "string" ? std::string("text") : t == "object" ? std::string("mapping") : t; };
  if (s.contains("$ref")) {
    const std::string r = s["$ref"];
    return r.substr(r.rfind('/') + 1);
  }
  if (s.contains("allOf") && s["allOf"].size() == 1) return schema_type(s["allOf"][0]);
  for (const char* alt : {"anyOf", "oneOf"})
    if (s.contains(alt) && !s.contains("type")) {
      std::string out;
      for (const auto& a : s[alt]) {
        const auto t = schema_type(a);
        if (out.find(t) == std::string::npos) out += (out.empty() ? "" : " or ") + t;
      }
      return out;
    }
  if (s.contains("type") && s["type"].is_string()) {
    const std::string t = s["type"];
    if (t == "array") {
      const std::string item = s.contains("items") ? schema_type(s["items"]) : "";
      return "list" + (item.empty() || item == "see text" ? std::string() : " of " + item);
    }
    return word(t);
  }
  if (s.contains("enum")) return "one of " + s["enum"].dump();
  if (s.contains("const")) return s["const"].dump();
  return "see text";
}

std::string custom_type(const KeySpec& k) { return schema_type(parse(k.schema, k.name)); }

std::string type_text(const KeySpec& k) {
  switch (k.type) {
    case KeyType::number: return "number" + range_text(k);
    case KeyType::integer: return "integer" + range_text(k);
    case KeyType::string: return "text";
    case KeyType::boolean: return "true/false";
    case KeyType::choice: {
      std::string s;
      for (auto o : k.options) s += (s.empty() ? "" : " | ") + std::string(o);
      return s;
    }
    case KeyType::points: return "[[x, y], ...]";
    case KeyType::table: return "mapping";
    case KeyType::table_map: return "NAME: mapping";
    case KeyType::table_list: return "list of mappings";
    case KeyType::custom: return custom_type(k);
  }
  return "";
}

std::string cell(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

}  // namespace

std::string key_reference_markdown() {
  std::string out;
  for (const auto& p : every_key_table()) {
    const auto& t = *p.table;
    out += "\n**`" + (p.path.empty() ? std::string("(top level)") : p.path) + "`**";
    if (!t.doc.empty()) out += ": " + cell(std::string(t.doc));
    out += "\n\n| key | type | default | what it is |\n|---|---|---|---|\n";
    if (!t.family.empty()) out += "| `driver` | `" + std::string(t.family) + "` | (required) | the driver family |\n";
    for (const auto& k : t.keys) {
      std::string def = k.required ? "(required)" : std::string(k.default_text);
      out += "| `" + std::string(k.name) + "` | " + cell(type_text(k)) + " | " + cell(def) + " | " +
             cell(std::string(k.doc)) + " |\n";
    }
  }
  return out;
}

}  // namespace pb::daemon
