// The animation engine's costs (goals from issues 2 and 16):
//   full evaluation          <= 20 ns per animation command (largest animated corpus file;
//                               a synthetic panel of 10,000 blocks), and <= 2x the
//                               interpolate-only loop below over the same model, in the same run
//   incremental evaluation   >= 100x faster than full, one dataref changing among 1,000 that
//                               each drive one block
//   parsing                  >= 200 MB/s on a large file dominated by geometry
// The corpus has no large geometry file (its largest is about 1 MB), so the parse benchmark
// builds one in memory by concatenating the largest corpus file until it passes 64 MB; that
// keeps the real mix of VT/IDX10/ANIM lines.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <fstream>
#include <random>
#include <span>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include "obj8/animation.hpp"

namespace {

namespace fs = std::filesystem;
using namespace pb::obj8;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Loaded {
  std::string name, text;
  pb::DatarefTable names;
  AnimModel model;
};

Loaded load(std::string name, std::string text) {
  Loaded l{std::move(name), std::move(text), {}, {}};
  pb::Diagnostics d;
  auto m = parse(l.text, {l.name}, l.names, d);
  if (!m) throw std::runtime_error(d.format());
  l.model = std::move(*m);
  return l;
}

std::vector<fs::path> corpus() {
  std::vector<fs::path> out;
  std::error_code ec;
  fs::path root = fs::path(PB_SHARED_DIR) / "corpus" / "obj8";
  if (!fs::is_directory(root, ec)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root, ec))
    if (e.is_regular_file() && e.path().extension() == ".obj") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// The corpus file with the most animation commands, and the largest corpus file by bytes.
const Loaded* most_animated() {
  static const Loaded* best = [] {
    Loaded* b = nullptr;
    for (const auto& f : corpus()) {
      auto l = new Loaded(load(f.filename().string(), slurp(f)));
      if (!b || l->model.commands.size() > b->model.commands.size()) std::swap(b, l);
      delete l;
    }
    return b;
  }();
  return best;
}

fs::path largest_file() {
  fs::path best;
  std::uintmax_t size = 0;
  for (const auto& f : corpus())
    if (fs::file_size(f) > size) size = fs::file_size(f), best = f;
  return best;
}

std::vector<double> random_values(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-2, 2);
  std::vector<double> v(n);
  for (auto& x : v) x = d(rng);
  return v;
}

// A synthetic panel: `blocks` blocks in parent/child pairs; each pair reads one of `refs`
// datarefs: a static placement, a keyed needle (4 keys), a child with a rotate and a hide.
std::string synthetic_panel(int blocks, int refs) {
  std::string t = "I\n800\nOBJ\n";
  for (int i = 0; i < blocks / 2; ++i) {
    std::string d = "sim/panel/ref[" + std::to_string(i % refs) + "]";
    t += "ANIM_begin\n ANIM_trans 0.1 0.2 0.3 0.1 0.2 0.3 0 0\n ANIM_rotate_begin 0 0 1 " + d +
         "\n  ANIM_rotate_key 0 0\n  ANIM_rotate_key 0.5 -90\n  ANIM_rotate_key 1 -270\n  ANIM_rotate_key 2 -300\n"
         " ANIM_rotate_end\n TRIS " + std::to_string(i * 6) + " 6\n ANIM_begin\n  ANIM_rotate 1 0 0 0 45 0 1 " + d +
         "\n  ANIM_hide 1.5 2 " + d + "\n ANIM_end\nANIM_end\n";
  }
  return t;
}

// One block per dataref, `refs` of them: the incremental case.
std::string one_block_per_ref(int refs) {
  std::string t;
  for (int i = 0; i < refs; ++i)
    t += "ANIM_begin\n ANIM_rotate_begin 0 0 1 sim/r[" + std::to_string(i) +
         "]\n  ANIM_rotate_key 0 0\n  ANIM_rotate_key 1 90\n  ANIM_rotate_key 2 135\n ANIM_rotate_end\n"
         " ANIM_trans 0 0 0 0 0.01 0 0 1 sim/r[" + std::to_string(i) + "]\nANIM_end\n";
  return t;
}

// seconds per command, printed with an SI prefix ("12.3n" = 12.3 ns); CPU time
void count_commands(benchmark::State& state, const AnimModel& m) {
  double cmds = static_cast<double>(m.commands.size());
  state.counters["commands"] = cmds;
  state.counters["time_per_command"] =
      benchmark::Counter(cmds, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void full_eval(benchmark::State& state, const Loaded& l) {
  Evaluator ev(l.model);
  auto v = random_values(l.names.size(), 1);
  for (auto _ : state) {
    ev.evaluate_all(v);
    benchmark::ClobberMemory();
  }
  count_commands(state, l.model);
}

// The baseline (issue 16): the least work any evaluator must do. A plain loop over the model's
// commands that reads each one's dataref (R5) and interpolates its keys (R3: find the segment,
// lerp; extrapolate along the end segments), or compares a show/hide range (R7), and keeps one
// result per command. No loops (R4), no visibility flags, no change tracking. Written here, not
// taken from the engine, so that changing the engine cannot move the baseline.
[[gnu::noinline]] void interpolate_only(const AnimModel& m, std::span<const double> values, std::vector<Vec3>& out) {
  for (std::size_t c = 0; c < m.commands.size(); ++c) {
    const Command& k = m.commands[c];
    double v = k.dataref < values.size() ? values[k.dataref] : 0.0;
    if (k.kind == CommandKind::show || k.kind == CommandKind::hide) {
      out[c] = {k.show_lo <= v && v <= k.show_hi ? 1.0 : 0.0, 0, 0};
      continue;
    }
    const auto& keys = k.keys;
    if (keys.size() == 1) {
      out[c] = keys[0].output;
      continue;
    }
    std::size_t i = 0;
    while (i + 2 < keys.size() && v >= keys[i + 1].input) ++i;
    const Key& a = keys[i];
    const Key& b = keys[i + 1];
    double t = (v - a.input) / (b.input - a.input);
    out[c] = {a.output.x + (b.output.x - a.output.x) * t, a.output.y + (b.output.y - a.output.y) * t,
              a.output.z + (b.output.z - a.output.z) * t};
  }
}

void interpolate_only_bench(benchmark::State& state, const Loaded& l) {
  std::vector<Vec3> out(l.model.commands.size());
  auto v = random_values(l.names.size(), 1);
  for (auto _ : state) {
    interpolate_only(l.model, v, out);
    benchmark::ClobberMemory();
  }
  count_commands(state, l.model);
}

const Loaded& synthetic_10000() {
  static const Loaded l = load("synthetic", synthetic_panel(10000, 1000));
  return l;
}

// One measure of the most animated corpus file, labelled with its name.
void on_most_animated(benchmark::State& state, void (*measure)(benchmark::State&, const Loaded&)) {
  const Loaded* l = most_animated();
  if (!l) return state.SkipWithError("no corpus under PB_SHARED_DIR/corpus/obj8");
  state.SetLabel(l->name);
  measure(state, *l);
}

// Each model is measured twice, the baseline first, so that the pair runs in the same minute.
void BM_InterpolateOnly_LargestAnimatedCorpusFile(benchmark::State& state) { on_most_animated(state, interpolate_only_bench); }
BENCHMARK(BM_InterpolateOnly_LargestAnimatedCorpusFile);

void BM_FullEval_LargestAnimatedCorpusFile(benchmark::State& state) { on_most_animated(state, full_eval); }
BENCHMARK(BM_FullEval_LargestAnimatedCorpusFile);

void BM_InterpolateOnly_Synthetic10000Blocks(benchmark::State& state) {
  state.SetLabel(std::to_string(synthetic_10000().model.blocks.size()) + " blocks");
  interpolate_only_bench(state, synthetic_10000());
}
BENCHMARK(BM_InterpolateOnly_Synthetic10000Blocks);

void BM_FullEval_Synthetic10000Blocks(benchmark::State& state) {
  state.SetLabel(std::to_string(synthetic_10000().model.blocks.size()) + " blocks");
  full_eval(state, synthetic_10000());
}
BENCHMARK(BM_FullEval_Synthetic10000Blocks);

const Loaded& incremental_panel() {
  static const Loaded l = load("one-per-ref", one_block_per_ref(1000));
  return l;
}

void BM_InterpolateOnly_1000BlocksOneRefEach(benchmark::State& state) { interpolate_only_bench(state, incremental_panel()); }
BENCHMARK(BM_InterpolateOnly_1000BlocksOneRefEach);

void BM_FullEval_1000BlocksOneRefEach(benchmark::State& state) { full_eval(state, incremental_panel()); }
BENCHMARK(BM_FullEval_1000BlocksOneRefEach);

void BM_Incremental_OneOf1000Refs(benchmark::State& state) {
  const Loaded& l = incremental_panel();
  Evaluator ev(l.model);
  auto v = random_values(l.names.size(), 2);
  ev.evaluate_all(v);
  std::vector<pb::DatarefId> ids(l.names.size());
  for (pb::DatarefId i = 0; i < ids.size(); ++i) ids[i] = i;
  std::size_t k = 0, reported = 0;
  for (auto _ : state) {
    pb::DatarefId id = ids[k++ % ids.size()];
    v[id] += 0.001;  // a real change, so the block is recomputed and reported
    auto changed = ev.evaluate_changed({&id, 1}, v);
    reported += changed.size();
    benchmark::DoNotOptimize(changed.data());
  }
  state.counters["blocks_reported_per_call"] = static_cast<double>(reported) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Incremental_OneOf1000Refs);

void BM_Frame_LargestAnimatedCorpusFile(benchmark::State& state) {
  const Loaded* l = most_animated();
  if (!l) return state.SkipWithError("no corpus");
  Evaluator ev(l->model);
  ev.evaluate_all(random_values(l->names.size(), 3));
  for (auto _ : state)
    for (BlockIndex b = 0; b < l->model.blocks.size(); ++b) benchmark::DoNotOptimize(ev.frame(b));
  state.counters["time_per_block"] = benchmark::Counter(static_cast<double>(l->model.blocks.size()),
                                                        benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Frame_LargestAnimatedCorpusFile);

void parse_bench(benchmark::State& state, const std::string& text) {
  for (auto _ : state) {
    pb::DatarefTable names;
    pb::Diagnostics d;
    auto m = parse(text, {"bench.obj"}, names, d);
    if (!m) return state.SkipWithError(d.format().c_str());
    benchmark::DoNotOptimize(m->commands.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(text.size()) * state.iterations());
}

void BM_Parse_LargestCorpusFile(benchmark::State& state) {
  fs::path f = largest_file();
  if (f.empty()) return state.SkipWithError("no corpus");
  static const std::string text = slurp(f);
  state.SetLabel(f.filename().string() + ", " + std::to_string(text.size() / 1024) + " KiB");
  parse_bench(state, text);
}
BENCHMARK(BM_Parse_LargestCorpusFile);

void BM_Parse_64MBGeometryFile(benchmark::State& state) {
  fs::path f = largest_file();
  if (f.empty()) return state.SkipWithError("no corpus");
  static const std::string text = [&] {
    std::string one = slurp(f), all;
    while (all.size() < (64u << 20)) all += one;  // header lines repeat: they are skipped commands
    return all;
  }();
  state.SetLabel(std::to_string(text.size() >> 20) + " MiB = " + f.filename().string() + " repeated");
  parse_bench(state, text);
}
BENCHMARK(BM_Parse_64MBGeometryFile)->Unit(benchmark::kMillisecond);

// The console output, then a table of the figures issue 16 asks for, from this same run: full
// evaluation beside the interpolate-only baseline per model, and incremental beside full. CPU
// time; with --benchmark_repetitions, the median of the repetitions.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  RatioReporter() : ConsoleReporter(isatty(STDOUT_FILENO) ? OO_ColorTabular : OO_Tabular) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      const std::string& name = r.run_name.function_name;
      if (auto it = r.counters.find("time_per_command"); it != r.counters.end())
        per_command_[name].push_back(it->second.value * 1e9);
      per_call_[name].push_back(r.GetAdjustedCPUTime() * to_ns(r.time_unit));
    }
    ConsoleReporter::ReportRuns(runs);
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    auto& out = GetOutputStream();
    char line[200];
    bool header = false;
    for (const char* model : {"LargestAnimatedCorpusFile", "Synthetic10000Blocks", "1000BlocksOneRefEach"}) {
      auto full = median(per_command_, std::string("BM_FullEval_") + model);
      auto base = median(per_command_, std::string("BM_InterpolateOnly_") + model);
      if (!full || !base) continue;
      if (!header) {
        out << "\nfull evaluation vs the interpolate-only loop (CPU ns per command; goal <= 2x)\n";
        std::snprintf(line, sizeof line, "%-28s %10s %18s %7s\n", "model", "full", "interpolate-only", "ratio");
        out << line;
        header = true;
      }
      std::snprintf(line, sizeof line, "%-28s %10.2f %18.2f %6.2fx\n", model, *full, *base, *full / *base);
      out << line;
    }
    auto full = median(per_call_, "BM_FullEval_1000BlocksOneRefEach");
    auto inc = median(per_call_, "BM_Incremental_OneOf1000Refs");
    if (full && inc) {
      std::snprintf(line, sizeof line, "\nincremental, 1 of 1,000 datarefs: %.1f ns per call vs full %.0f ns: %.0fx (goal >= 100x)\n",
                    *inc, *full, *full / *inc);
      out << line;
    }
  }

 private:
  using Figures = std::map<std::string, std::vector<double>>;
  static double to_ns(benchmark::TimeUnit u) {
    switch (u) {
      case benchmark::kNanosecond: return 1;
      case benchmark::kMicrosecond: return 1e3;
      case benchmark::kMillisecond: return 1e6;
      case benchmark::kSecond: return 1e9;
    }
    return 1;
  }
  static std::optional<double> median(Figures& f, const std::string& name) {
    auto it = f.find(name);
    if (it == f.end() || it->second.empty()) return std::nullopt;
    auto& v = it->second;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
  }
  Figures per_command_, per_call_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;  // the console format only (--benchmark_out still writes its file)
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
