#include "drivers/sim/sim_settings.hpp"

#include <filesystem>

#include "config/device_section.hpp"
#include "config/read_every_setting.hpp"

namespace pb::sim {

namespace {

using config::KeyType;

const config::KeyTable& generator_keys() {
  static const config::KeyTable t{
      .id = "sim_generator",
      .doc = "a simulated input channel: what it generates",
      .keys = {
          {.name = "generate", .type = KeyType::choice,
           .doc = "the waveform; none: 0, or what is injected or replayed, reported at start and after a dropout as "
                  "a device reports its state; silent: only what is injected or replayed (a joystick at rest sends "
                  "nothing)",
           .options = {"none", "silent", "constant", "steps", "ramp", "sine", "square", "noise"}, .default_text = "none"},
          {.name = "value", .type = KeyType::number, .doc = "constant: the value", .default_text = "0"},
          {.name = "min", .type = KeyType::number, .doc = "sine, square, noise: the low end", .default_text = "0"},
          {.name = "max", .type = KeyType::number, .doc = "sine, square, noise: the high end", .default_text = "1"},
          {.name = "from", .type = KeyType::number, .doc = "ramp: the start value (same as min)", .default_text = "0"},
          {.name = "to", .type = KeyType::number, .doc = "ramp: the end value (same as max)", .default_text = "1"},
          {.name = "period", .type = KeyType::number, .doc = "sine, square: seconds per cycle", .min = 1e-3,
           .default_text = "1"},
          {.name = "duration", .type = KeyType::number, .doc = "ramp: seconds from start to end (same as period)",
           .min = 1e-3, .default_text = "1"},
          {.name = "phase", .type = KeyType::number, .doc = "fraction of a period, 0..1", .min = 0, .max = 1,
           .default_text = "0"},
          {.name = "repeat", .type = KeyType::boolean,
           .doc = "ramp: start again at the end (a saw-tooth); false: hold at the end", .default_text = "true"},
          {.name = "steps", .type = KeyType::points, .doc = "steps: [[seconds, value], ...], times increasing"},
          {.name = "seed", .type = KeyType::integer, .doc = "noise: random seed", .min = 0, .max = 1 << 30,
           .default_text = "1"},
          {.name = "rate_hz", .type = KeyType::number, .doc = "this channel's sample rate (default: the device's)",
           .min = 0.1, .max = 10000.0},
          {.name = "resolution", .type = KeyType::number,
           .doc = "values are rounded to this step (a sensor's counts); 0: not rounded", .min = 0.0,
           .default_text = "0"},
      },
      .extra_schema = R"j({"if": {"type": "object", "properties": {"generate": {"const": "steps"}}, "required": ["generate"]},
                           "then": {"required": ["steps"]}})j",
      .short_form = R"j({"type": "null"})j"};
  return t;
}

const config::KeyTable& fault_keys() {
  static const config::KeyTable t{
      .id = "sim_fault",
      .doc = "a fault injected into the device's inputs",
      .keys = {
          {.name = "kind", .type = KeyType::choice,
           .doc = "dropout: the device goes offline; stuck: values freeze; noise: added noise; latency: samples late",
           .options = {"dropout", "stuck", "noise", "latency"}, .required = true},
          {.name = "at", .type = KeyType::number, .doc = "seconds from the start of the run", .min = 0,
           .required = true},
          {.name = "duration", .type = KeyType::number, .doc = "seconds", .min = 0, .required = true},
          {.name = "channel", .type = KeyType::string, .doc = "stuck, noise: one channel (default every channel)"},
          {.name = "amount", .type = KeyType::number, .doc = "noise: amplitude; latency: seconds", .min = 0,
           .default_text = "0"},
      }};
  return t;
}

std::string relative_to_panel(const std::string& panel_file, const std::string& path) {
  std::filesystem::path p(path);
  if (p.is_relative()) p = std::filesystem::path(panel_file).parent_path() / p;
  return p.string();
}

std::optional<GeneratorSpec> read_generator(config::MapReader& r) {
  GeneratorSpec g;
  auto kind = r.choice("generate");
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
  if (auto v = r.number("period")) g.period = *v;
  if (auto v = r.number("duration")) g.period = *v;
  if (auto v = r.number("phase")) g.phase = *v;
  if (auto v = r.boolean("repeat")) g.repeat = *v;
  if (auto v = r.integer("seed")) g.seed = static_cast<unsigned>(*v);
  if (auto v = r.number("rate_hz")) g.rate_hz = *v;
  if (auto v = r.number("resolution")) g.resolution = *v;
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

const config::KeyTable& sim_keys() {
  static const config::KeyTable t{
      .id = "sim_device",
      .family = "sim",
      .doc = "a simulated device: generated or replayed inputs, recorded outputs, fault injection",
      .keys = {
          {.name = "rate_hz", .type = KeyType::number, .doc = "generator sample rate", .min = 0.1, .max = 10000.0,
           .default_text = "100"},
          config::kReadEveryKey,
          {.name = "channels", .type = KeyType::table_map, .doc = "input channels: CHANNEL: { generate: ..., ... }",
           .sub = &generator_keys()},
          {.name = "outputs", .type = KeyType::custom, .doc = "declared output channels; absent: any name is accepted",
           .schema = R"j({"type": "array", "items": {"type": "string"}})j"},
          {.name = "replay", .type = KeyType::string,
           .doc = "JSON lines {\"t\":S,\"channel\":C,\"value\":V} to play (relative to the panel file)"},
          {.name = "record", .type = KeyType::string,
           .doc = "JSON lines of every output write (relative to the panel file)"},
          {.name = "faults", .type = KeyType::table_list, .doc = "faults to inject: [{ kind, at, duration, ... }]",
           .sub = &fault_keys()},
      }};
  return t;
}

namespace {

// Every key of the section into `s`, and the checks across keys; read_section() keeps `s`
// only if this said no error.
void read_sim(config::MapReader& device, SimSettings& s) {
  auto& diags = device.diags();
  if (auto v = device.number("rate_hz")) s.rate_hz = *v;
  s.read_every = config::read_every_ms(device);
  if (device.has("channels")) {
    auto ch = device.node("channels");
    if (!ch.IsMap()) {
      device.error("channels", "expected a mapping of CHANNEL: { generate: sine|square|ramp|steps|noise|constant|none|silent, ... }");
    } else {
      config::check_unique_keys(ch, device.file(), diags, device.key_path("channels"));
      for (const auto& kv : ch) {
        const std::string name = kv.first.Scalar();
        config::MapReader r(kv.second, device.file(), diags, device.key_path("channels") + "." + name, &generator_keys());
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
        config::MapReader r(list[i], device.file(), diags, device.key_path("faults") + "[" + std::to_string(i) + "]",
                            &fault_keys());
        FaultSpec f;
        auto kind = r.choice("kind");
        if (kind == "dropout") f.kind = FaultKind::dropout;
        if (kind == "stuck") f.kind = FaultKind::stuck;
        if (kind == "noise") f.kind = FaultKind::noise;
        if (kind == "latency") f.kind = FaultKind::latency;
        if (auto v = r.number("at")) f.at = *v;
        if (auto v = r.number("duration")) f.duration = *v;
        if (auto v = r.string("channel")) f.channel = *v;
        if (auto v = r.number("amount")) f.amount = *v;
        r.finish();
        s.faults.push_back(f);
      }
    }
  }
  device.finish();
}

}  // namespace

std::optional<SimSettings> parse_sim_settings(config::MapReader& device) {
  return config::read_section(device, sim_keys(), read_sim);
}

}  // namespace pb::sim
