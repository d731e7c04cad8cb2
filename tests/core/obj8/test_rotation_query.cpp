// RotationQuery (R10 resolved once): on every real file of the corpus and on random values, a
// query reads exactly what rotation_about() computes, for every block and every axis a
// rotation of the file uses (and its opposite), and 0 for an axis no rotation uses.
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "obj8_test_util.hpp"
#include "support/skip_or_fail.hpp"

namespace pb::obj8::test {
namespace {

namespace fs = std::filesystem;

// Every block x every axis the file rotates about (both senses): query == rotation_about, to the bit.
std::size_t expect_queries_match(const AnimModel& model, const Evaluator& ev) {
  std::vector<Vec3> axes{{0, 0, 1}};
  for (const auto& c : model.commands)
    if (c.kind == CommandKind::rotate) axes.push_back(c.axis), axes.push_back({-c.axis.x, -c.axis.y, -c.axis.z});
  std::size_t checked = 0;
  for (BlockIndex b = 0; b < model.blocks.size(); ++b)
    for (const auto& a : axes) {
      const auto q = ev.rotation_query(b, a);
      EXPECT_EQ(ev.rotation_of(q), ev.rotation_about(b, a)) << "block line " << model.blocks[b].line;
      ++checked;
    }
  return checked;
}

TEST(RotationQuery, ReadsWhatRotationAboutComputesOnEveryCorpusFile) {
  const auto files = corpus_files();
  if (files.empty()) PB_SKIP_LOUDLY("no corpus at " << PB_SHARED_DIR << "/corpus/obj8 (configure with -DPB_SHARED_DIR=...)");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(-500, 500);
  std::size_t checked = 0;
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    Scene s(slurp(f));
    ASSERT_TRUE(s.ok()) << s.messages();
    Evaluator ev(*s.model);
    for (int round = 0; round < 3; ++round) {
      std::vector<double> v(s.names.size());
      for (double& x : v) x = value(rng);
      ev.evaluate_all(v);
      checked += expect_queries_match(*s.model, ev);
    }
  }
  EXPECT_GT(checked, 1000u);
}

TEST(RotationQuery, NestedChainSumsParallelAndSubtractsAntiparallelAndIgnoresOtherAxes) {
  Scene s(
      "ANIM_begin\n"
      "ANIM_rotate 0 0 1 10 10 0 1 sim/c\n"        // constant 10 about +z
      "ANIM_begin\n"
      "ANIM_rotate_begin 0 0 -1 sim/a\n"            // -z: subtracted
      "ANIM_rotate_key 0 0\nANIM_rotate_key 1 90\n"
      "ANIM_rotate_end\n"
      "ANIM_rotate 1 0 0 45 45 0 1 sim/c\n"         // x: not about z
      "ANIM_end\n"
      "ANIM_end\n");
  ASSERT_TRUE(s.ok()) << s.messages();
  Evaluator ev(*s.model);
  std::vector<double> v(s.names.size(), 0.5);
  ev.evaluate_all(v);
  const auto q = ev.rotation_query(1, {0, 0, 2});  // any length: normalised
  ASSERT_EQ(q.terms.size(), 2u);
  EXPECT_NE(q.terms[0].minus, q.terms[1].minus);  // one each way
  EXPECT_DOUBLE_EQ(ev.rotation_of(q), 10.0 - 45.0);
  EXPECT_TRUE(ev.rotation_query(1, {0, 1, 0}).terms.empty());
  EXPECT_TRUE(ev.rotation_query(1, {0, 0, 0}).terms.empty());   // no axis: reads 0, as rotation_about
  EXPECT_TRUE(ev.rotation_query(99, {0, 0, 1}).terms.empty());  // no such block
  EXPECT_EQ(ev.rotation_of(ev.rotation_query(99, {0, 0, 1})), ev.rotation_about(99, {0, 0, 1}));
}

}  // namespace
}  // namespace pb::obj8::test
