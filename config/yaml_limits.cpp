#include "config/yaml_limits.hpp"

#include <yaml-cpp/yaml.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <sstream>
#include <unordered_map>
#include <vector>

namespace pb::config {

namespace {

struct PastLimit {
  Diagnostic d;
};

// Counts nodes as the readers will see them: an alias adds every node its anchor expanded to
// (nested aliases included), so the count is that of the expanded tree, computed without it.
class LimitCounter final : public YAML::EventHandler {
 public:
  LimitCounter(const std::string& file, const YamlLimits& l) : file_(file), limits_(l) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t a) override { leaf(m, a); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t a, const std::string&) override { leaf(m, a); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t a) override {
    const auto it = sizes_.find(a);
    add(it == sizes_.end() ? 1 : it->second, m, a);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a, YAML::EmitterStyle::value) override {
    open(m, a, "sequence");
  }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a, YAML::EmitterStyle::value) override {
    open(m, a, "mapping");
  }
  void OnSequenceEnd() override { close(); }
  void OnMapEnd() override { close(); }
  // yaml-cpp numbers a document's anchors 1, 2, ... in the order it meets them.
  void OnAnchor(const YAML::Mark&, const std::string& name) override { anchor_names_.push_back(name); }

 private:
  struct Frame {
    YAML::anchor_t anchor;
    std::size_t start;  // nodes counted before this collection
  };

  SourcePos pos(const YAML::Mark& m) const { return {file_, m.line + 1, m.column + 1}; }

  std::string anchor_name(YAML::anchor_t a) const {
    return a >= 1 && a <= anchor_names_.size() ? anchor_names_[a - 1] : std::to_string(a);
  }

  void leaf(const YAML::Mark& m, YAML::anchor_t a) {
    add(1, m, 0);
    if (a) sizes_[a] = 1;
  }

  void open(const YAML::Mark& m, YAML::anchor_t a, const char* what) {
    add(1, m, 0);
    stack_.push_back({a, count_ - 1});
    if (static_cast<int>(stack_.size()) > limits_.max_depth) {
      throw PastLimit{{Severity::error, pos(m),
                       "this " + std::string(what) + " is nested " + std::to_string(stack_.size()) +
                           " levels deep, past the limit of " + std::to_string(limits_.max_depth) +
                           " for a panel file",
                       "a real panel nests about 6 levels: flatten it (is it the right file?)"}};
    }
  }

  void close() {
    if (stack_.empty()) return;
    const Frame f = stack_.back();
    stack_.pop_back();
    if (f.anchor) sizes_[f.anchor] = count_ - f.start;
  }

  void add(std::size_t n, const YAML::Mark& m, YAML::anchor_t alias) {
    count_ = n > limits_.max_nodes - std::min(count_, limits_.max_nodes) ? limits_.max_nodes + 1 : count_ + n;
    if (count_ <= limits_.max_nodes) return;
    const std::string limit = std::to_string(limits_.max_nodes);
    if (alias) {
      throw PastLimit{{Severity::error, pos(m),
                       "the alias *" + anchor_name(alias) + " brings the panel file past the limit of " + limit +
                           " YAML nodes with its aliases expanded (an alias repeats all that its anchor holds, "
                           "so nested aliases multiply)",
                       "write the repeated part out once, or nest fewer aliases"}};
    }
    throw PastLimit{{Severity::error, pos(m),
                     "the panel file has more than " + limit + " YAML nodes, the limit for a panel file",
                     "a real panel has a few thousand: split it, one file per panel (is it the right file?)"}};
  }

  const std::string& file_;
  const YamlLimits& limits_;
  std::size_t count_ = 0;
  std::vector<Frame> stack_;
  std::unordered_map<YAML::anchor_t, std::size_t> sizes_;
  std::vector<std::string> anchor_names_;
};

}  // namespace

bool check_yaml_limits(const std::string& text, const std::string& file, Diagnostics& diags, const YamlLimits& limits) {
  std::istringstream in(text);
  LimitCounter counter(file, limits);
  try {
    YAML::Parser parser(in);
    parser.HandleNextDocument(counter);  // the first document: the one YAML::Load reads
  } catch (const PastLimit& p) {
    diags.add(p.d);
    return false;
  } catch (const YAML::Exception&) {
    // A syntax error: YAML::Load reports it.
  }
  return true;
}

}  // namespace pb::config
