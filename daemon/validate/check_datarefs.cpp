#include "daemon/validate/check_datarefs.hpp"

#include <set>

#include "config/text_file.hpp"
#include "dataref/datarefs_file.hpp"
#include "diag/suggest.hpp"

namespace pb::daemon {

namespace {

class Checker {
 public:
  Checker(const DatarefsFile& file, Diagnostics& diags) : file_(file), diags_(diags) {}

  // `what` names the key ("inputs[0].to"); `own` is false for an .obj file's names (warnings:
  // the aircraft's file is not the user's to fix).
  // `shown_as_text`: a text output's field, where a whole byte[N] is a text (check_text_field
  // says whether its format fits), not an array read without [i].
  void check(const std::string& text, const SourcePos& at, const std::string& what, bool writes, bool own,
             bool shown_as_text = false) {
    std::string why;
    const auto name = parse_dataref_name(text, &why);
    if (!name) return;  // reported by the loader
    const std::string base(name->base);
    const auto* info = file_.find(base);
    const std::string in_file = "DataRefs.txt";
    if (!info) {
      const std::string close = closest(base, file_.names());
      const std::string mean = close.empty() ? "" : " (did you mean '" + close + "'?)";
      if (base.starts_with("sim/"))
        report(own, at, what + ": " + base + " is not in " + in_file + mean,
               close.empty() ? "X-Plane publishes every sim/ dataref in it: check the name" : "");
      else if (!close.empty())
        diags_.warning(at, what + ": " + base + " is not in " + in_file + mean,
                       "a plugin's datarefs are not in DataRefs.txt; if this is one, ignore this");
      return;
    }
    if (name->index >= 0 && info->array_size == 0) {
      report(own, at, what + ": " + base + " is not an array (" + info->type + " in DataRefs.txt)", "write " + base);
    } else if (name->index >= info->array_size && info->array_size > 0) {
      report(own, at,
             what + ": index " + std::to_string(name->index) + " is past the end of " + base + ", a " + info->type +
                 " (indices 0 to " + std::to_string(info->array_size - 1) + ")",
             "");
    } else if (name->index < 0 && info->array_size > 0 && !(shown_as_text && info->type.starts_with("byte"))) {
      diags_.warning(at, what + ": " + base + " is an array (" + info->type + "); without [i] only its first element is used",
                     "name the element: " + base + "[0]");
    }
    if (writes && !info->writable)
      report(own, at, what + ": " + base + " is not writable (DataRefs.txt says n): X-Plane ignores what this input writes",
             "look for a writable dataref that does this, or a command (Commands.txt)");
  }

  // A text output's field: a byte[N] dataref (a text) takes %s, any other a number format;
  // `length` (the bytes read over UDP) no more than N. `what` names the output.
  void check_text_field(const TemplateField& field, const config::TextOutputSpec& out, const std::string& what) {
    const SourcePos& at = out.format_pos;
    const auto name = parse_dataref_name(field.dataref, nullptr);
    if (!name) return;
    const std::string base(name->base);
    const auto* info = file_.find(base);
    if (!info) return;  // check() says so
    const bool bytes = info->type.starts_with("byte") && name->index < 0;
    if (bytes && !field.format.text())
      diags_.error(at, what + ": " + base + " is a text (" + info->type + " in DataRefs.txt); a number format shows only dashes",
                   "show it with %s, e.g. format: \"%s\" (or one byte as a number: " + base + "[0])");
    else if (!bytes && field.format.text())
      diags_.error(at, what + ": " + field.dataref + " is a number (" + info->type + " in DataRefs.txt); %s shows a text dataref (byte[N])",
                   "show it with a number format, e.g. \"%g\" or \"%07.3f\"");
    else if (bytes && info->array_size > 0 && out.length > info->array_size)
      diags_.error(out.length_pos.line > 0 ? out.length_pos : at, what + ": length " + std::to_string(out.length) + " is more than " + base + " holds (" + info->type + ")",
                   "write length: " + std::to_string(info->array_size));
  }

 private:
  void report(bool own, const SourcePos& at, std::string msg, std::string hint) {
    if (own) diags_.error(at, std::move(msg), std::move(hint));
    else diags_.warning(at, std::move(msg), std::move(hint));
  }

  const DatarefsFile& file_;
  Diagnostics& diags_;
};

// Where command `c` of an animation names its dataref.
SourcePos command_pos(const config::AnimationSpec& a, const obj8::Command& c, const std::string& panel_file) {
  if (a.source_file != panel_file) return {a.source_file, c.line, c.dataref_column};
  if (a.snippet_column > 0) return {panel_file, c.line, c.dataref_column + a.snippet_column - 1};
  return a.snippet_pos;
}

void check_animation(const config::PanelConfig& panel, const config::AnimationSpec& a, const std::string& what,
                     Checker& checker) {
  const auto& m = *a.model;
  std::set<DatarefId> seen;
  // The selected block and its ancestors: every command that moves what the outputs read.
  for (obj8::BlockIndex b = a.block; b != obj8::kNoBlock; b = m.blocks[b].parent)
    for (auto ci : m.blocks[b].commands) {
      const auto& c = m.commands[ci];
      if (c.dataref == kNoDataref || !seen.insert(c.dataref).second) continue;
      checker.check(panel.datarefs->name(c.dataref), command_pos(a, c, panel.file), what, false,
                    a.source_file == panel.file);
    }
}

}  // namespace

void check_datarefs(const config::PanelConfig& panel, const std::string& path, const SourcePos& named_at,
                    Diagnostics& diags) {
  std::string why;
  auto text = config::read_text_file(path, {.what = "DataRefs.txt file", .max_bytes = config::kMaxDatarefsFileBytes},
                                     &why);
  if (!text) {
    diags.error(named_at, path + ": " + why, "give X-Plane's Resources/plugins/DataRefs.txt");
    return;
  }
  auto file = DatarefsFile::parse(*text, path, diags);
  if (!file) return;
  Checker checker(*file, diags);
  for (std::size_t i = 0; i < panel.inputs.size(); ++i) {
    const auto& in = panel.inputs[i];
    if (!in.to.empty()) checker.check(in.to, in.to_pos, "inputs[" + std::to_string(i) + "].to", true, true);
  }
  for (std::size_t i = 0; i < panel.outputs.size(); ++i) {
    const auto& out = panel.outputs[i];
    if (out.source == config::OutputSource::dataref)
      checker.check(out.dataref, out.from_pos, "outputs[" + std::to_string(i) + "].from", false, true);
  }
  for (std::size_t i = 0; i < panel.text_outputs.size(); ++i) {
    const auto& out = panel.text_outputs[i];
    const std::string what = "outputs (" + out.label + ")";
    for (const auto& field : out.text.fields) {
      checker.check(field.dataref, out.format_pos, what, false, true, true);
      checker.check_text_field(field, out, what);
    }
  }
  for (const auto& a : panel.animations)
    if (a.model) check_animation(panel, a, "animations." + a.name, checker);
  for (const auto& aircraft : panel.aircraft)
    for (const auto& a : aircraft.animations)
      if (a.model) check_animation(panel, a, "aircraft." + aircraft.icao + "." + a.name, checker);
}

}  // namespace pb::daemon
