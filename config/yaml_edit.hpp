#pragma once
// In-place edits of a YAML text: a value replaced, a key added to a mapping, an entry appended
// to a sequence or inserted into it, and every other byte of the file kept as it was (comments, order, layout,
// quoting). The web console saves calibrations with it; a re-dump would lose the user's file.
//
// How: the text is parsed with yaml-cpp, whose marks give where each node starts; where it
// ends is found from the text (a flow collection by its brackets, a quoted scalar by its
// quote, a plain scalar at the end of its line or its flow item, a block collection at the
// end of its last child). Each edit is a byte range of the original text and its replacement;
// result() applies them all. A node whose extent cannot be found with certainty (a block
// scalar, an alias, a multi-line plain scalar) is refused with a message, never guessed.
//
// Values are given as YAML flow text (flow_text() writes one from JSON-like values).
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace pb::config {

// A key of a mapping or an index of a sequence, from the document's top.
using YamlPathItem = std::variant<std::string, std::size_t>;
using YamlPath = std::vector<YamlPathItem>;
std::string path_text(const YamlPath& path);  // "outputs[2].calibrate"

class YamlEditor {
 public:
  struct Edit {
    std::size_t pos = 0, len = 0;  // the replaced range of the original text
    std::string text;
  };
  // nullopt with `error` set when the text does not parse.
  static std::optional<YamlEditor> parse(std::string text, std::string* error);

  // Sets the value at `path` (its last item a key of a mapping, or an index of a sequence) to
  // `flow_value`. An absent key is added to its mapping (which must exist). Error text or
  // nullopt.
  std::optional<std::string> set(const YamlPath& path, const std::string& flow_value);
  // Appends a mapping entry (key, flow value pairs, in order) to the sequence at `path`; an
  // absent top-level key gets a new block sequence at the end of the file.
  std::optional<std::string> append(const YamlPath& path, const std::vector<std::pair<std::string, std::string>>& entry);
  // Inserts a mapping entry into the sequence at `path` before its item `index` (the size of
  // the sequence, or an absent or empty one: appends). In a block list the entry's lines go
  // before that item, and before the comment lines right above it at the dashes' column
  // (they describe that item); in a flow list it goes before the item.
  std::optional<std::string> insert(const YamlPath& path, std::size_t index,
                                    const std::vector<std::pair<std::string, std::string>>& entry);

  const std::string& original() const { return text_; }
  const std::vector<Edit>& edits() const { return edits_; }
  std::string result() const;

 private:
  explicit YamlEditor(std::string text);
  struct Impl;
  std::string text_;
  std::vector<Edit> edits_;
  std::size_t bom_ = 0;  // yaml-cpp's marks start after a UTF-8 byte order mark
};

// A YAML flow value: a number, a string (quoted only where a plain one would not read back
// the same), a list of values, or a mapping of key: value.
struct FlowValue {
  std::variant<double, std::string, std::vector<FlowValue>, std::vector<std::pair<std::string, FlowValue>>> v;
};
std::string flow_text(const FlowValue& value);
std::string flow_scalar(std::string_view s);  // the string as a plain or double-quoted scalar
std::string flow_number(double v);
std::string flow_pairs(const std::vector<std::pair<double, double>>& points);  // [[a, b], [c, d]]

}  // namespace pb::config
