#pragma once
// Shared helpers of the OBJ8 tests: parse a text, give datarefs values by name, evaluate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "obj8/animation.hpp"

namespace pb::obj8::test {

// R6: compare with 1e-6 relative (absolute near zero).
inline ::testing::AssertionResult Near(double got, double want) {
  double tol = 1e-6 * std::max(1.0, std::fabs(want));
  if (std::fabs(got - want) <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "got " << got << ", want " << want;
}

// The .obj files of shared/corpus/obj8 (PB_SHARED_DIR), sorted; none when it is absent.
inline std::vector<std::filesystem::path> corpus_files() {
  namespace fs = std::filesystem;
  std::vector<fs::path> out;
  const fs::path root = fs::path(PB_SHARED_DIR) / "corpus" / "obj8";
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root, ec))
    if (e.is_regular_file() && e.path().extension() == ".obj") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One parsed text. Not movable: the evaluator points into the model.
class Scene {
 public:
  explicit Scene(std::string_view text) { model = parse(text, {"test.obj"}, names, diags); }
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  bool ok() const { return model.has_value(); }
  std::string messages() const { return diags.format(); }

  // Values by dataref name; names the file does not read are ignored.
  std::vector<double> values(const std::map<std::string, double>& by_name) const {
    std::vector<double> v(names.size(), 0.0);
    for (const auto& [n, x] : by_name)
      if (auto id = names.find(n)) v[*id] = x;
    return v;
  }
  Evaluator evaluate(const std::map<std::string, double>& by_name = {}) const {
    Evaluator ev(*model);
    auto v = values(by_name);
    ev.evaluate_all(v);
    return ev;
  }

  DatarefTable names;
  Diagnostics diags;
  std::optional<AnimModel> model;
};

// "ANIM_begin\n<body>\nANIM_end\n"
inline std::string block(std::string_view body) { return "ANIM_begin\n" + std::string(body) + "\nANIM_end\n"; }

// The value of the first command of a one-block snippet, for dataref t.
inline Vec3 value_of(std::string_view body, double t) {
  Scene s(block(body));
  EXPECT_TRUE(s.ok()) << s.messages();
  if (!s.ok()) return {};
  return s.evaluate({{"t", t}}).command_value(0);
}

// Text of the first error, or "" if none.
inline std::string first_error(std::string_view text) {
  Scene s(text);
  for (const auto& d : s.diags.items())
    if (d.severity == Severity::error) return d.format();
  return {};
}

}  // namespace pb::obj8::test
