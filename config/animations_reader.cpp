// The `animations:` section: NAME: { anim: "<OBJ8 snippet>" } or { obj: FILE, block: {...} }.
// OBJ8 diagnostics of a snippet are moved to where the snippet's text stands in the YAML file.
#include <filesystem>
#include <fstream>
#include <sstream>

#include "config/panel_sections.hpp"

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
  a.allow({"block"});  // known even when absent, so that a misspelt `block:` is suggested
  if (!a.has("block")) return std::nullopt;
  auto b = a.map("block");
  obj8::BlockSelector sel;
  int set = 0;
  if (auto v = b.integer("line", Need::optional, 1)) sel.line = static_cast<int>(*v), ++set;
  if (auto v = b.integer("tris", Need::optional, 0)) sel.tris_offset = *v, ++set;
  if (auto v = b.string("dataref")) sel.dataref = *v, ++set;
  b.finish();
  if (set != 1) {
    diags.error(b.where(), b.path() + ": choose the block by exactly one of line: (its ANIM_begin), tris: (a TRIS offset it draws) or dataref: (one its commands read)");
    return std::nullopt;
  }
  return sel;
}

std::string candidates(const obj8::AnimModel& m) {
  std::string out;
  for (std::size_t i = 0; i < m.blocks.size() && i < 20; ++i)
    out += (i ? ", " : "") + std::string("line ") + std::to_string(m.blocks[i].line);
  if (m.blocks.size() > 20) out += ", ...";
  return out;
}

std::optional<std::string> read_file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void read_animation(const std::string& name, const YAML::Node& node, const SourcePos& pos, PanelConfig& cfg,
                    const std::string& yaml_text, Diagnostics& diags) {
  MapReader a(node, cfg.file, diags, "animations." + name);
  if (!a.valid()) return;
  AnimationSpec spec;
  spec.name = name;
  spec.pos = pos;
  Diagnostics local;
  std::optional<obj8::AnimModel> model;
  const bool has_anim = a.has("anim"), has_obj = a.has("obj");
  if (has_anim == has_obj) {
    diags.error(a.where(), a.path() + (has_anim ? ": give either anim: (an OBJ8 snippet) or obj: (an .obj file), not both"
                                                : ": give anim: (an OBJ8 snippet) or obj: (an .obj file)"));
    a.allow({"anim", "obj", "block"});
    a.finish();
    return;
  }
  if (has_anim) {
    auto n = a.node("anim");
    auto text = to_string(n, cfg.file, diags, a.key_path("anim"));
    if (!text) {
      a.allow({"block"});
      a.finish();
      return;
    }
    spec.source_file = cfg.file;
    model = obj8::parse(*text, {cfg.file}, *cfg.datarefs, local);
    const auto where = locate_snippet(n, yaml_text);
    for (auto d : local.items()) {
      d.where = where.map(d.where, cfg.file);
      d.message = a.path() + ": " + d.message;
      diags.add(std::move(d));
    }
  } else {
    auto rel = a.string("obj");
    if (!rel) {
      a.allow({"block"});
      a.finish();
      return;
    }
    std::filesystem::path p(*rel);
    if (p.is_relative()) p = std::filesystem::path(cfg.file).parent_path() / p;
    spec.source_file = p.string();
    auto text = read_file_text(spec.source_file);
    if (!text) {
      a.error("obj", "cannot read '" + spec.source_file + "' (paths are relative to the panel file)");
      a.allow({"block"});
      a.finish();
      return;
    }
    model = obj8::parse(*text, {spec.source_file}, *cfg.datarefs, local);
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
    if (auto* msg = std::get_if<std::string>(&r)) {
      diags.error(a.where("block"), a.key_path("block") + ": " + *msg);
      return;
    }
    spec.block = std::get<obj8::BlockIndex>(r);
  } else if (model->blocks.size() == 1) {
    spec.block = 0;
  } else {
    diags.error(a.where(), a.path() + ": " + std::to_string(model->blocks.size()) +
                               " blocks; choose one with block: { line: N } (blocks at " + candidates(*model) + ")");
    return;
  }
  spec.model = std::make_shared<const obj8::AnimModel>(std::move(*model));
  cfg.animations.push_back(std::move(spec));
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
    if (name.empty() || name.find_first_of("./ ") != std::string::npos) {
      diags.error(pos, "animations: a name has no '.', '/' or spaces (outputs write NAME.rotation), got '" + name + "'");
      continue;
    }
    read_animation(name, kv.second, pos, cfg, yaml_text, diags);
  }
}

}  // namespace pb::config
