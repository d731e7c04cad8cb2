// Every real OBJ8 file of shared/corpus/obj8 parses (R0-R0c) and evaluates to finite numbers
// (R3-R10) with random dataref values, fully and incrementally.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "obj8_test_util.hpp"
#include "support/skip_or_fail.hpp"

namespace pb::obj8::test {
namespace {

namespace fs = std::filesystem;

bool finite(const Mat4& m) {
  for (double x : m)
    if (!std::isfinite(x)) return false;
  return true;
}

TEST(Obj8Corpus, EveryFileParsesAndEvaluatesToFiniteNumbers) {
  auto files = corpus_files();
  if (files.empty())
    PB_SKIP_LOUDLY("no corpus: " << PB_SHARED_DIR
                                  << "/corpus/obj8 is absent or has no .obj files (configure with -DPB_SHARED_DIR=...)");
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> value(-1000, 1000);
  std::size_t animated = 0, commands = 0;
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    std::string text = slurp(f);
    Scene s(text);
    ASSERT_TRUE(s.ok()) << s.messages();
    EXPECT_FALSE(s.diags.has_errors());
    animated += !s.model->blocks.empty();
    commands += s.model->commands.size();
    Evaluator inc(*s.model);
    for (int round = 0; round < 5; ++round) {
      std::vector<double> v(s.names.size());
      for (double& x : v) x = round == 0 ? 0.0 : value(rng);
      std::vector<DatarefId> all(v.size());
      for (DatarefId id = 0; id < all.size(); ++id) all[id] = id;
      inc.evaluate_changed(all, v);
      Evaluator full(*s.model);
      full.evaluate_all(v);
      for (std::uint32_t c = 0; c < s.model->commands.size(); ++c) {
        Vec3 x = full.command_value(c);
        ASSERT_TRUE(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z)) << "command line " << s.model->commands[c].line;
      }
      for (BlockIndex b = 0; b < s.model->blocks.size(); ++b) {
        ASSERT_TRUE(finite(full.frame(b))) << "block line " << s.model->blocks[b].line;
        ASSERT_EQ(full.frame(b), inc.frame(b));
        ASSERT_EQ(full.visible(b), inc.visible(b));
        ASSERT_TRUE(std::isfinite(full.rotation_about(b, {0, 0, 1})));
        ASSERT_TRUE(std::isfinite(full.translation_along(b, {0, 1, 0})));
      }
    }
  }
  // The corpus README promises 97 animated files; fewer would mean blocks were missed.
  EXPECT_GE(animated, 90u);
  EXPECT_GE(commands, 330u);  // 338 in the corpus as shipped
}

}  // namespace
}  // namespace pb::obj8::test
