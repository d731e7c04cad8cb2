// Properties over randomly generated files: R2 (shuffled keys == sorted), incremental == full
// after every change of a random sequence, R1 (a static or two-key rotate == its key-table twin).
#include <algorithm>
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
    int keys = integer(1, 6);
    for (int k = 0; k < keys; ++k)
      out += rot ? "ANIM_rotate_key " + n(real(-3, 3)) + " " + n(real(-400, 400)) + "\n"
                 : "ANIM_trans_key " + n(real(-3, 3)) + " " + n(real(-1, 1)) + " " + n(real(-1, 1)) + " " + n(real(-1, 1)) + "\n";
    if (integer(0, 3) == 0) out += "ANIM_keyframe_loop " + n(real(0.5, 4)) + "\n";
    return out + (rot ? "ANIM_rotate_end\n" : "ANIM_trans_end\n");
  }

  std::mt19937& rng() { return rng_; }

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
