// Properties over randomly generated files: R2 (shuffled keys == sorted), incremental == full
// after every change of a random sequence, full == the rules read literally (R3-R7),
// R1 (a static or two-key rotate == its key-table twin).
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "obj8_test_util.hpp"

namespace pb::obj8::test {
namespace {

constexpr int kDatarefs = 8;

class Gen {
 public:
  explicit Gen(unsigned seed) : rng_(seed) {}
  double real(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  std::string ref() { return integer(0, 9) == 0 ? "none" : "d" + std::to_string(integer(0, kDatarefs - 1)); }
  std::string axis() {
    switch (integer(0, 3)) {
      case 0: return "0 0 1";
      case 1: return "0 0 -1";
      case 2: return "1 0 0";
      default: return n(real(-1, 1)) + " " + n(real(-1, 1)) + " " + n(real(0.1, 1));
    }
  }
  static std::string n(double v) {
    std::ostringstream o;
    o.precision(17);
    o << v;
    return o.str();
  }

  // A random well-formed file: nested blocks, every kind of command, loops.
  std::string file() {
    std::string out = "I\n800\nOBJ\n";
    int depth = 0, lines = integer(5, 60);
    bool has_cmd = false;
    for (int i = 0; i < lines; ++i) {
      int what = integer(0, 9);
      if (depth == 0 || what == 0) {
        out += "ANIM_begin\n";
        ++depth;
        has_cmd = false;
        continue;
      }
      if (what == 1) {
        out += "ANIM_end\n";
        --depth;
        has_cmd = true;  // conservatively: the parent may or may not have commands
        continue;
      }
      switch (what) {
        case 2: out += "ANIM_rotate " + axis() + " " + n(real(-90, 90)) + " " + n(real(-90, 90)) + "\n"; break;
        case 3: out += "ANIM_rotate " + axis() + " " + n(real(-360, 360)) + " " + n(real(-360, 360)) + " " + n(real(-2, 0)) + " " + n(real(0.1, 2)) + " " + ref() + "\n"; break;
        case 4: out += "ANIM_trans " + n(real(-1, 1)) + " 0 " + n(real(-1, 1)) + " " + n(real(-1, 1)) + " 1 0 0 " + n(real(0.5, 3)) + " " + ref() + "\n"; break;
        case 5: out += (integer(0, 1) ? "ANIM_show " : "ANIM_hide ") + n(real(-1, 1)) + " " + n(real(-1, 2)) + " " + ref() + "\n"; break;
        case 6: case 7: out += table(); break;
        default: out += "TRIS " + std::to_string(integer(0, 999)) + " 3\nVT 1 2 3 4 5 6 7 8\n"; continue;
      }
      if (integer(0, 4) == 0) out += "ANIM_keyframe_loop " + n(real(0, 3)) + "\n";
      has_cmd = true;
    }
    (void)has_cmd;
    while (depth-- > 0) out += "ANIM_end\n";
    return out;
  }

  std::string table() {
    bool rot = integer(0, 1);
    std::string out = rot ? "ANIM_rotate_begin " + axis() + " " + ref() + "\n" : "ANIM_trans_begin " + ref() + "\n";
    int keys = integer(1, max_keys);
    for (int k = 0; k < keys; ++k)
      out += rot ? "ANIM_rotate_key " + n(real(-3, 3)) + " " + n(real(-400, 400)) + "\n"
                 : "ANIM_trans_key " + n(real(-3, 3)) + " " + n(real(-1, 1)) + " " + n(real(-1, 1)) + " " + n(real(-1, 1)) + "\n";
    if (integer(0, 3) == 0) out += "ANIM_keyframe_loop " + n(real(0.5, 4)) + "\n";
    return out + (rot ? "ANIM_rotate_end\n" : "ANIM_trans_end\n");
  }

  std::mt19937& rng() { return rng_; }
  int max_keys = 6;  // per key table

 private:
  std::mt19937 rng_;
};

void expect_same_state(const Scene& s, const Evaluator& a, const Evaluator& b, const std::string& where) {
  for (std::uint32_t c = 0; c < s.model->commands.size(); ++c) {
    Vec3 x = a.command_value(c), y = b.command_value(c);
    ASSERT_TRUE(x.x == y.x && x.y == y.y && x.z == y.z) << where << " command " << c;
  }
  for (BlockIndex blk = 0; blk < s.model->blocks.size(); ++blk) {
    ASSERT_EQ(a.visible(blk), b.visible(blk)) << where << " block " << blk;
    ASSERT_EQ(a.frame(blk), b.frame(blk)) << where << " block " << blk;
  }
}

TEST(Obj8Properties, IncrementalEqualsFullAfterEveryChange) {
  Gen g(20261212);
  for (int file = 0; file < 150; ++file) {
    std::string text = g.file();
    Scene s(text);
    ASSERT_TRUE(s.ok()) << s.messages() << text;
    Evaluator inc(*s.model);
    std::vector<double> v(s.names.size(), 0.0);
    inc.evaluate_all(v);
    Evaluator before = inc;
    for (int step = 0; step < 40; ++step) {
      std::vector<DatarefId> changed;
      for (int k = g.integer(1, 3); k > 0 && !v.empty(); --k) {
        auto id = static_cast<DatarefId>(g.integer(0, static_cast<int>(v.size()) - 1));
        v[id] = g.integer(0, 3) == 0 ? v[id] : g.real(-4, 4);  // sometimes "changed" to the same value
        changed.push_back(id);
      }
      auto reported = inc.evaluate_changed(changed, v);
      std::vector<BlockIndex> rep(reported.begin(), reported.end());
      Evaluator full(*s.model);
      full.evaluate_all(v);
      std::string where = "file " + std::to_string(file) + " step " + std::to_string(step);
      expect_same_state(s, inc, full, where);
      // Every block whose state changed is reported.
      for (BlockIndex blk = 0; blk < s.model->blocks.size(); ++blk) {
        if (before.visible(blk) != full.visible(blk) || before.frame(blk) != full.frame(blk)) {
          ASSERT_NE(std::find(rep.begin(), rep.end(), blk), rep.end()) << where << " block " << blk << "\n" << text;
        }
      }
      before = full;
      if (HasFatalFailure()) return;
    }
  }
}

// The rules read literally, from the model, with nothing precomputed: what the evaluator's
// tables must agree with.
class Literal {
 public:
  Literal(const AnimModel& m, std::span<const double> values) : m_(m), values_(values) {}

  // R5, R4, then R3 by finding the segment and interpolating (or R7's range test, as 0/1).
  Vec3 value(std::uint32_t c) const {
    const Command& k = m_.commands[c];
    double v = k.dataref < values_.size() ? values_[k.dataref] : 0.0;
    if (k.loop > 0) v -= k.loop * std::floor(v / k.loop), v = v >= k.loop ? 0.0 : v;
    if (k.kind == CommandKind::show || k.kind == CommandKind::hide) return {k.show_lo <= v && v <= k.show_hi ? 1.0 : 0.0, 0, 0};
    const auto& keys = k.keys;
    if (keys.size() == 1) return keys[0].output;
    std::size_t i = 0;
    while (i + 2 < keys.size() && v >= keys[i + 1].input) ++i;
    const Key &a = keys[i], &b = keys[i + 1];
    double t = (v - a.input) / (b.input - a.input);
    Vec3 out{a.output.x + (b.output.x - a.output.x) * t, a.output.y + (b.output.y - a.output.y) * t,
             a.output.z + (b.output.z - a.output.z) * t};
    return k.kind == CommandKind::rotate ? Vec3{out.x, 0, 0} : out;
  }

  // R7: the flag after the first `count` own commands of block b, from the flag it started with.
  bool flag(BlockIndex b, std::size_t count) const {
    const Block& blk = m_.blocks[b];
    bool vis = blk.parent == kNoBlock || flag(blk.parent, blk.parent_commands_before);
    for (std::size_t i = 0; i < count; ++i) {
      const Command& k = m_.commands[blk.commands[i]];
      if ((k.kind == CommandKind::show || k.kind == CommandKind::hide) && value(blk.commands[i]).x != 0)
        vis = k.kind == CommandKind::show;
    }
    return vis;
  }
  bool visible(BlockIndex b) const { return flag(b, m_.blocks[b].commands.size()); }

 private:
  const AnimModel& m_;
  std::span<const double> values_;
};

// R6: within 1e-6 relative; infinities and NaN where the rules give them.
bool close(double got, double want) {
  if (std::isnan(want) || std::isinf(want)) return std::isnan(want) ? std::isnan(got) : got == want;
  return static_cast<bool>(Near(got, want));
}

TEST(Obj8Properties, FullEqualsTheRulesReadLiterally) {
  Gen g(16);
  g.max_keys = 24;  // long tables too (their segment is found by bisection)
  const double odd[] = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::quiet_NaN(), 0.0, 1e300};
  for (int file = 0; file < 200; ++file) {
    std::string text = g.file();
    Scene s(text);
    ASSERT_TRUE(s.ok()) << s.messages() << text;
    Evaluator ev(*s.model);
    for (int round = 0; round < 8; ++round) {
      std::vector<double> v(s.names.size());
      for (double& x : v) x = g.integer(0, 15) == 0 ? odd[g.integer(0, 4)] : g.real(-4, 4);
      // Sometimes fewer values than datarefs: the rest read 0 (R5), on the checked path.
      std::span<const double> given(v.data(), round % 3 == 2 ? v.size() / 2 : v.size());
      ev.evaluate_all(given);
      Literal rules(*s.model, given);
      for (std::uint32_t c = 0; c < s.model->commands.size(); ++c) {
        Vec3 got = ev.command_value(c), want = rules.value(c);
        ASSERT_TRUE(close(got.x, want.x) && close(got.y, want.y) && close(got.z, want.z))
            << "command line " << s.model->commands[c].line << " got " << got.x << " " << got.y << " " << got.z << " want "
            << want.x << " " << want.y << " " << want.z << "\n" << text;
      }
      for (BlockIndex b = 0; b < s.model->blocks.size(); ++b)
        ASSERT_EQ(ev.visible(b), rules.visible(b)) << "block line " << s.model->blocks[b].line << "\n" << text;
    }
  }
}

TEST(Obj8Properties, CopiesShareTablesNotState) {
  Scene s(block("ANIM_rotate 0 0 1 0 90 0 1 t\nANIM_hide 0.5 1 t"));
  Evaluator a = s.evaluate({{"t", 0.25}});
  Evaluator b = a;
  b.evaluate_all(s.values({{"t", 0.75}}));
  EXPECT_TRUE(Near(a.rotation_about(0, {0, 0, 1}), 22.5));
  EXPECT_TRUE(a.visible(0));
  EXPECT_TRUE(Near(b.rotation_about(0, {0, 0, 1}), 67.5));
  EXPECT_FALSE(b.visible(0));
}

TEST(Obj8Properties, R2_ShuffledKeysEqualSorted) {
  Gen g(7);
  for (int round = 0; round < 200; ++round) {
    std::vector<std::pair<double, double>> keys;
    for (int k = g.integer(1, 10); k > 0; --k) keys.push_back({std::round(g.real(-50, 50) * 8) / 8, g.real(-720, 720)});
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end(), [](auto& a, auto& b) { return a.first == b.first; }), keys.end());
    auto write = [&](const std::vector<std::pair<double, double>>& ks) {
      std::string t = "ANIM_rotate_begin 0 0 1 t\n";
      for (auto [i, o] : ks) t += "ANIM_rotate_key " + Gen::n(i) + " " + Gen::n(o) + "\n";
      return block(t + "ANIM_rotate_end");
    };
    auto shuffled = keys;
    std::shuffle(shuffled.begin(), shuffled.end(), g.rng());
    Scene a(write(keys)), b(write(shuffled));
    ASSERT_TRUE(a.ok() && b.ok());
    for (int i = 0; i < 10; ++i) {
      double t = g.real(-80, 80);
      ASSERT_EQ(a.evaluate({{"t", t}}).command_value(0).x, b.evaluate({{"t", t}}).command_value(0).x) << t;
    }
  }
}

TEST(Obj8Properties, R1_RotateEqualsItsKeyTableTwin) {
  Gen g(11);
  for (int round = 0; round < 200; ++round) {
    std::string ax = g.axis();
    double r1 = g.real(-360, 360), r2 = g.real(-360, 360), v1 = g.real(-5, 5), v2 = g.real(-5, 5);
    bool keyed = g.integer(0, 1);
    std::string simple = keyed ? "ANIM_rotate " + ax + " " + Gen::n(r1) + " " + Gen::n(r2) + " " + Gen::n(v1) + " " + Gen::n(v2) + " t"
                               : "ANIM_rotate " + ax + " " + Gen::n(r1) + " " + Gen::n(r2);
    std::string twin = "ANIM_rotate_begin " + ax + (keyed ? " t" : "") + "\nANIM_rotate_key " + Gen::n(keyed ? v1 : 0) + " " + Gen::n(r1) +
                       "\nANIM_rotate_key " + Gen::n(keyed ? v2 : 0) + " " + Gen::n(r2) + "\nANIM_rotate_end";
    Scene a(block(simple)), b(block(twin));
    ASSERT_TRUE(a.ok() && b.ok()) << a.messages() << b.messages();
    for (int i = 0; i < 5; ++i) {
      double t = g.real(-10, 10);
      auto ea = a.evaluate({{"t", t}}), eb = b.evaluate({{"t", t}});
      ASSERT_EQ(ea.command_value(0).x, eb.command_value(0).x);
      ASSERT_EQ(ea.frame(0), eb.frame(0));
    }
  }
}

TEST(Obj8Properties, R1_TransEqualsItsKeyTableTwin) {
  Gen g(13);
  for (int round = 0; round < 100; ++round) {
    double p[6];
    for (double& x : p) x = g.real(-3, 3);
    double v1 = g.real(-5, 5), v2 = g.real(-5, 5);
    std::string simple = "ANIM_trans";
    for (double x : {p[0], p[1], p[2], p[3], p[4], p[5], v1, v2}) {
      simple += ' ';
      simple += Gen::n(x);
    }
    simple += " t";
    std::string twin = "ANIM_trans_begin t\nANIM_trans_key " + Gen::n(v1) + " " + Gen::n(p[0]) + " " + Gen::n(p[1]) + " " + Gen::n(p[2]) +
                       "\nANIM_trans_key " + Gen::n(v2) + " " + Gen::n(p[3]) + " " + Gen::n(p[4]) + " " + Gen::n(p[5]) + "\nANIM_trans_end";
    Scene a(block(simple)), b(block(twin));
    ASSERT_TRUE(a.ok() && b.ok());
    double t = g.real(-10, 10);
    ASSERT_EQ(a.evaluate({{"t", t}}).frame(0), b.evaluate({{"t", t}}).frame(0));
  }
}

}  // namespace
}  // namespace pb::obj8::test
