#include "drivers/sim/sim_settings.hpp"

#include <filesystem>

namespace pb::sim {

namespace {

const std::vector<std::string> kGenerators = {"none", "silent", "constant", "steps", "ramp", "sine", "square", "noise"};
const std::vector<std::string> kFaults = {"dropout", "stuck", "noise", "latency"};

std::string relative_to_panel(const std::string& panel_file, const std::string& path) {
  std::filesystem::path p(path);
  if (p.is_relative()) p = std::filesystem::path(panel_file).parent_path() / p;
  return p.string();
}

std::optional<GeneratorSpec> read_generator(config::MapReader& r) {
  GeneratorSpec g;
  auto kind = r.choice("generate", kGenerators);
  const std::string k = kind.value_or("none");
  if (k == "none") g.kind = GeneratorKind::none;
  if (k == "silent") g.kind = GeneratorKind::silent;
  if (k == "constant") g.kind = GeneratorKind::constant;
  if (k == "steps") g.kind = GeneratorKind::steps;
  if (k == "ramp") g.kind = GeneratorKind::ramp;
  if (k == "sine") g.kind = GeneratorKind::sine;
  if (k == "square") g.kind = GeneratorKind::square;
  if (k == "noise") g.kind = GeneratorKind::noise;
  if (auto v = r.number("value")) g.value = *v;
  if (auto v = r.number("min")) g.min = *v;
  if (auto v = r.number("max")) g.max = *v;
  if (auto v = r.number("from")) g.min = *v;
  if (auto v = r.number("to")) g.max = *v;
  if (auto v = r.number("period", config::Need::optional, 1e-3)) g.period = *v;
  if (auto v = r.number("duration", config::Need::optional, 1e-3)) g.period = *v;
  if (auto v = r.number("phase", config::Need::optional, 0.0, 1.0)) g.phase = *v;
  if (auto v = r.boolean("repeat")) g.repeat = *v;
  if (auto v = r.integer("seed", config::Need::optional, 0, 1 << 30)) g.seed = static_cast<unsigned>(*v);
  if (auto v = r.number("rate_hz", config::Need::optional, 0.1, 10000.0)) g.rate_hz = *v;
  if (auto p = r.pairs("steps", g.kind == GeneratorKind::steps ? config::Need::required : config::Need::optional)) {
    for (std::size_t i = 1; i < p->size(); ++i)
      if ((*p)[i].first <= (*p)[i - 1].first) {
        r.error("steps", "the times (first numbers) must increase from step to step");
        return std::nullopt;
      }
    g.steps = *p;
  }
  r.finish();
  return g;
}

}  // namespace

std::optional<SimSettings> parse_sim_settings(config::MapReader& device) {
  auto& diags = device.diags();
  const auto errors = diags.error_count();
  SimSettings s;
  // Known even when absent, so that a misspelt one is suggested ("did you mean 'channels'?").
  device.allow({"driver", "channels", "outputs", "faults"});
  if (auto v = device.number("rate_hz", config::Need::optional, 0.1, 10000.0)) s.rate_hz = *v;
  if (device.has("channels")) {
    auto ch = device.node("channels");
    if (!ch.IsMap()) {
      device.error("channels", "expected a mapping of CHANNEL: { generate: sine|square|ramp|steps|noise|constant|none|silent, ... }");
    } else {
      config::check_unique_keys(ch, device.file(), diags, device.key_path("channels"));
      for (const auto& kv : ch) {
        const std::string name = kv.first.Scalar();
        config::MapReader r(kv.second, device.file(), diags, device.key_path("channels") + "." + name);
        if (auto g = read_generator(r)) s.inputs[name] = *g;
      }
    }
  }
  if (device.has("outputs")) {
    auto outs = device.node("outputs");
    if (!outs.IsSequence()) device.error("outputs", "expected a list of output channel names, e.g. [servo.0, servo.1]");
    else
      for (const auto& o : outs)
        if (auto name = config::to_string(o, device.file(), diags, device.key_path("outputs"))) s.outputs.push_back(*name);
  }
  if (auto v = device.string("replay")) s.replay = relative_to_panel(device.file(), *v);
  if (auto v = device.string("record")) s.record = relative_to_panel(device.file(), *v);
  if (device.has("faults")) {
    auto list = device.node("faults");
    if (!list.IsSequence()) {
      device.error("faults", "expected a list of { kind: dropout|stuck|noise|latency, at: S, duration: S, ... }");
    } else {
      for (std::size_t i = 0; i < list.size(); ++i) {
        config::MapReader r(list[i], device.file(), diags, device.key_path("faults") + "[" + std::to_string(i) + "]");
        FaultSpec f;
        auto kind = r.choice("kind", kFaults, config::Need::required);
        if (kind == "dropout") f.kind = FaultKind::dropout;
        if (kind == "stuck") f.kind = FaultKind::stuck;
        if (kind == "noise") f.kind = FaultKind::noise;
        if (kind == "latency") f.kind = FaultKind::latency;
        if (auto v = r.number("at", config::Need::required, 0.0)) f.at = *v;
        if (auto v = r.number("duration", config::Need::required, 0.0)) f.duration = *v;
        if (auto v = r.string("channel")) f.channel = *v;
        if (auto v = r.number("amount", config::Need::optional, 0.0)) f.amount = *v;
        r.finish();
        s.faults.push_back(f);
      }
    }
  }
  device.finish();
  if (diags.error_count() > errors) return std::nullopt;
  return s;
}

}  // namespace pb::sim
