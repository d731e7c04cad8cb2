// The `animations:` section: NAME: { anim: "<OBJ8 snippet>" } or { obj: FILE, block: {...} }.
// OBJ8 diagnostics of a snippet are moved to where the snippet's text stands in the YAML file.
#include <algorithm>
#include <filesystem>

#include "config/panel_keys.hpp"
#include "config/panel_sections.hpp"
#include "config/text_file.hpp"

namespace pb::config {

namespace {

// Where line k (1-based) of a scalar's text stands in the YAML file. A block scalar (| or >)
// starts on the line after its indicator, each text line one file line, shifted by the
// indentation; any other scalar is one YAML line (its \n are escapes), so every snippet line
// maps to the scalar's own position.
struct SnippetMap {
  bool block = false;
  int first_line = 0;  // file line of snippet line 1
  int column = 0;      // file column of snippet column 1
  SourcePos map(const SourcePos& p, const std::string& file) const {
    if (!block) return {file, first_line, column};
    return {file, first_line + p.line - 1, p.column + column - 1};
  }
};

SnippetMap locate_snippet(const YAML::Node& n, const std::string& yaml_text) {
  SnippetMap m;
  const auto mark = n.Mark();
  m.first_line = mark.line + 1;
  m.column = mark.column + 1;
  if (mark.pos < 0 || static_cast<std::size_t>(mark.pos) >= yaml_text.size()) return m;
  const char c = yaml_text[static_cast<std::size_t>(mark.pos)];
  if (c != '|' && c != '>') {
    if (c == '"' || c == '\'') m.column += 1;
    return m;
  }
  m.block = true;
  auto nl = yaml_text.find('\n', static_cast<std::size_t>(mark.pos));
  if (nl == std::string::npos) return m;
  std::size_t indent = 0;
  while (nl + 1 + indent < yaml_text.size() && yaml_text[nl + 1 + indent] == ' ') ++indent;
  m.first_line = mark.line + 2;
  m.column = static_cast<int>(indent) + 1;
  return m;
}

std::optional<obj8::BlockSelector> read_selector(MapReader& a, Diagnostics& diags) {
  if (!a.has("block")) return std::nullopt;
  auto b = a.map("block");
  obj8::BlockSelector sel;
  int set = 0;
  if (auto v = b.string("name")) sel.name = *v, ++set;
  if (auto v = b.integer("line")) sel.line = static_cast<int>(*v), ++set;
  if (auto v = b.integer("tris")) sel.tris_offset = *v, ++set;
  if (auto v = b.string("dataref")) sel.dataref = *v, ++set;
  const auto errors = diags.error_count();
  b.finish();
  if (set == 0 && diags.error_count() > errors) return std::nullopt;  // a misspelt key: said once, above
  if (set != 1) {
    diags.error(b.where(), b.path() + ": choose the block by exactly one of name: (the Blender object's name), line: "
                                      "(of its ANIM_begin), tris: (a TRIS offset it draws) or dataref: (one its "
                                      "commands read)");
    return std::nullopt;
  }
  return sel;
}

std::vector<obj8::BlockIndex> every_block(const obj8::AnimModel& m) {
  std::vector<obj8::BlockIndex> all(m.blocks.size());
  for (obj8::BlockIndex b = 0; b < m.blocks.size(); ++b) all[b] = b;
  return all;
}

// An entry that has both anim: and obj:, or neither: one error, and its other keys are
// checked against both forms.
const KeyTable& either_animation_keys() {
  static const KeyTable t{.id = "anim_or_obj_animation",
                          .keys = {anim_animation_keys().keys[0], obj_animation_keys().keys[0],
                                   anim_animation_keys().keys[1]}};
  return t;
}

// One entry, read into `into`; `path` names it in messages ("animations.asi",
// "aircraft.SR22.asi").
void read_animation(const std::string& name, const std::string& path, const YAML::Node& node, const SourcePos& pos,
                    PanelConfig& cfg, const std::string& yaml_text, Diagnostics& diags,
                    std::vector<AnimationSpec>& into) {
  const bool has_anim = node.IsMap() && node["anim"], has_obj = node.IsMap() && node["obj"];
  const KeyTable* table = has_anim == has_obj ? &either_animation_keys()
                          : has_anim          ? &anim_animation_keys()
                                              : &obj_animation_keys();
  MapReader a(node, cfg.file, diags, path, table);
  if (!a.valid()) return;
  AnimationSpec spec;
  spec.name = name;
  spec.pos = pos;
  Diagnostics local;
  std::optional<obj8::AnimModel> model;
  // A snippet in a block scalar (anim: |) counts its lines in the panel file's lines, as
  // editors and messages do; `line:` counted from the snippet's start is still accepted.
  std::optional<SnippetMap> snippet;
  int snippet_lines = 0;
  if (has_anim == has_obj) {
    diags.error(a.where(), a.path() + (has_anim ? ": give either anim: (an OBJ8 snippet) or obj: (an .obj file), not both"
                                                : ": give anim: (an OBJ8 snippet) or obj: (an .obj file)"));
    a.finish();
    return;
  }
  if (has_anim) {
    auto n = a.node("anim");
    auto text = to_string(n, cfg.file, diags, a.key_path("anim"));
    if (!text) {
      a.finish();
      return;
    }
    spec.source_file = cfg.file;
    model = obj8::parse(*text, {cfg.file, kMaxObjCommands}, *cfg.datarefs, local);
    snippet = locate_snippet(n, yaml_text);
    for (auto d : local.items()) {
      d.where = snippet->map(d.where, cfg.file);
      d.message = a.path() + ": " + d.message;
      diags.add(std::move(d));
    }
    snippet_lines = static_cast<int>(std::count(text->begin(), text->end(), '\n')) + 1;
    if (model && snippet->block) obj8::shift_lines(*model, snippet->first_line - 1);
    spec.snippet_column = snippet->block ? snippet->column : 0;
    spec.snippet_pos = snippet->map({cfg.file, 1, 1}, cfg.file);
  } else {
    auto rel = a.string("obj");
    if (!rel) {
      a.finish();
      return;
    }
    std::filesystem::path p(*rel);
    if (p.is_relative()) p = std::filesystem::path(cfg.file).parent_path() / p;
    spec.source_file = p.string();
    std::string why;
    auto text = read_text_file(spec.source_file,
                               {.what = ".obj file", .max_bytes = kMaxObjFileBytes, .refuse_nul = false}, &why);
    if (!text) {
      a.error("obj", spec.source_file + ": " + why + " (paths are relative to the panel file)");
      a.finish();
      return;
    }
    model = obj8::parse(*text, {spec.source_file, kMaxObjCommands}, *cfg.datarefs, local);
    diags.append(local);
  }
  auto sel = read_selector(a, diags);
  a.finish();
  if (!model || (a.has("block") && !sel)) return;  // a bad block: is reported, once
  if (model->blocks.empty()) {
    diags.error(a.where(), a.path() + ": has no ANIM_begin block to drive an output");
    return;
  }
  if (sel) {
    auto r = obj8::select_block(*model, *cfg.datarefs, *sel);
    // A line counted from the snippet's start (the form before file lines): accepted when no
    // block stands at that file line, with a warning saying the line to write.
    if (std::holds_alternative<std::string>(r) && sel->line && snippet && snippet->block && *sel->line >= 1 &&
        *sel->line <= snippet_lines) {
      auto old = *sel;
      old.line = *sel->line + snippet->first_line - 1;
      auto r2 = obj8::select_block(*model, *cfg.datarefs, old);
      if (std::holds_alternative<obj8::BlockIndex>(r2)) {
        diags.warning(a.where("block"),
                      a.key_path("block") + ": line " + std::to_string(*sel->line) +
                          " counts from the snippet's start, but block lines count in the panel file",
                      "write line: " + std::to_string(*old.line));
        r = r2;
      }
    }
    if (auto* msg = std::get_if<std::string>(&r)) {
      diags.error(a.where("block"), a.key_path("block") + ": " + *msg);
      return;
    }
    spec.block = std::get<obj8::BlockIndex>(r);
  } else if (model->blocks.size() == 1) {
    spec.block = 0;
  } else {
    diags.error(a.where(), a.path() + ": " + std::to_string(model->blocks.size()) +
                               " blocks; choose one with block: { name: ... } or block: { line: N }:" +
                               obj8::block_list(*model, *cfg.datarefs, every_block(*model)));
    return;
  }
  spec.model = std::make_shared<const obj8::AnimModel>(std::move(*model));
  into.push_back(std::move(spec));
}

bool valid_animation_name(const std::string& name) {
  return !name.empty() && name.find_first_of("./ ") == std::string::npos;
}

std::string animation_names(const PanelConfig& cfg) {
  std::string names;
  for (const auto& a : cfg.animations) names += (names.empty() ? "" : ", ") + a.name;
  return names.empty() ? "none" : names;
}

// ICAO: { NAME: entry, ... }: each NAME one of animations:.
void read_aircraft_entry(const std::string& icao, const YAML::Node& node, const SourcePos& pos, PanelConfig& cfg,
                         const std::string& yaml_text, Diagnostics& diags) {
  const std::string path = "aircraft." + icao;
  if (!node.IsMap() || node.size() == 0) {
    diags.error(pos, path + ": expected the animations this aircraft changes, NAME: { obj: FILE, block: {...} } (or "
                            "{ anim: SNIPPET }), NAME one of animations: (" + animation_names(cfg) + ")");
    return;
  }
  check_unique_keys(node, cfg.file, diags, path);
  AircraftSpec a{icao, pos, {}};
  for (const auto& kv : node) {
    const std::string name = kv.first.Scalar();
    const auto at = pos_of(kv.first, cfg.file);
    if (!cfg.animation(name)) {
      diags.error(at, path + ": no animation named '" + name + "' to replace; an aircraft's entry replaces one of "
                             "animations: (" + animation_names(cfg) + ")");
      continue;
    }
    read_animation(name, path + "." + name, kv.second, at, cfg, yaml_text, diags, a.animations);
  }
  cfg.aircraft.push_back(std::move(a));
}

}  // namespace

void read_animations(MapReader& top, PanelConfig& cfg, const std::string& yaml_text, Diagnostics& diags) {
  auto node = top.node("animations");
  if (!node.IsDefined() || node.IsNull()) return;
  if (!node.IsMap()) {
    top.error("animations", "expected a mapping of NAME: { anim: ... } or NAME: { obj: FILE, block: {...} }");
    return;
  }
  check_unique_keys(node, cfg.file, diags, "animations");
  for (const auto& kv : node) {
    const std::string name = kv.first.Scalar();
    const auto pos = pos_of(kv.first, cfg.file);
    if (!valid_animation_name(name)) {
      diags.error(pos, "animations: a name has no '.', '/' or spaces (outputs write NAME.rotation), got '" + name + "'");
      continue;
    }
    read_animation(name, "animations." + name, kv.second, pos, cfg, yaml_text, diags, cfg.animations);
  }
}

void read_aircraft(MapReader& top, PanelConfig& cfg, const std::string& yaml_text, Diagnostics& diags) {
  auto node = top.node("aircraft");
  if (!node.IsDefined() || node.IsNull()) return;
  if (!node.IsMap()) {
    top.error("aircraft", "expected a mapping of ICAO: { NAME: { obj: FILE, block: {...} } }, ICAO as X-Plane's "
                          "acf_ICAO says it (C172, SR22, B738)");
    return;
  }
  check_unique_keys(node, cfg.file, diags, "aircraft");
  for (const auto& kv : node) {
    const std::string icao = kv.first.Scalar();
    const auto pos = pos_of(kv.first, cfg.file);
    if (icao.empty() || icao.size() > 39 || icao.find_first_of(" \t") != std::string::npos) {
      diags.error(pos, "aircraft: '" + icao + "' is not an ICAO type as acf_ICAO holds it (1 to 39 characters, no "
                       "spaces: C172, SR22, B738)");
      continue;
    }
    read_aircraft_entry(icao, kv.second, pos, cfg, yaml_text, diags);
  }
}

}  // namespace pb::config
