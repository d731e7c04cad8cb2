// PanelRuntime::build: from a validated PanelConfig to drivers, inputs, evaluators and outputs,
// with every channel bound. Errors name FILE:LINE:COL of the reference that failed.
#include <set>

#include "links/mqtt/share_pattern.hpp"
#include "obj8/motion.hpp"

#include "daemon/runtime/runtime_parts.hpp"

namespace pb::daemon {

namespace {

std::vector<Point> to_points(const config::Points& p) {
  std::vector<Point> out;
  for (const auto& [x, y] : p) out.push_back({x, y});
  return out;
}

std::optional<PiecewiseLinear> table(const config::Points& p, const SourcePos& pos, const std::string& what,
                                     Diagnostics& diags) {
  if (p.empty()) return PiecewiseLinear();
  std::string why;
  auto t = PiecewiseLinear::make(to_points(p), &why);
  if (!t) diags.error(pos, what + ": " + why);
  return t;
}

std::optional<AxisParams> axis_params(const config::InputSpec& in, Diagnostics& diags) {
  AxisParams p;
  auto cal = table(in.axis.calibrate, in.pos, "calibrate", diags);
  if (!cal) return std::nullopt;
  p.calibrate = *cal;
  p.invert = in.axis.invert;
  p.centre = in.axis.centre;
  // A `deadzone` on an axis without a centre (a throttle) is the dead travel at both ends.
  if (in.axis.centre) p.deadzone = in.axis.deadzone;
  else p.deadzone_ends = {in.axis.deadzone, in.axis.deadzone};
  if (in.axis.deadzone_ends > 0) p.deadzone_ends = {in.axis.deadzone_ends, in.axis.deadzone_ends};
  p.curve.exponent = in.axis.curve;
  if (!in.axis.curve_table.empty()) {
    auto c = table(in.axis.curve_table, in.pos, "curve", diags);
    if (!c) return std::nullopt;
    p.curve.table = *c;
  }
  p.smooth = in.axis.smooth;
  p.min_change = in.axis.min_change;
  if (auto err = AxisInput::validate(p)) {
    diags.error(in.pos, "input " + in.from.front().text() + ": " + *err);
    return std::nullopt;
  }
  return p;
}

std::optional<SwitchParams> switch_params(const config::InputSpec& in, Diagnostics& diags) {
  SwitchParams p;
  p.on = in.on;
  p.off = in.off;
  switch (in.kind) {
    case config::InputKind::momentary: p.mode = SwitchMode::momentary; break;
    case config::InputKind::toggle: p.mode = SwitchMode::toggle; break;
    case config::InputKind::hysteresis:
      p.mode = SwitchMode::analog;
      p.hysteresis = {in.hysteresis_lo, in.hysteresis_hi};
      break;
    default:
      p.mode = SwitchMode::multi;
      p.positions = in.values;
      p.default_value = in.none_value;
  }
  if (auto err = SwitchInput::validate(p)) {
    diags.error(in.pos, "input: " + *err);
    return std::nullopt;
  }
  return p;
}

std::optional<EncoderParams> encoder_params(const config::InputSpec& in, Diagnostics& diags) {
  EncoderParams p;
  p.detent = in.encoder.transitions;
  p.step = in.encoder.step;
  if (!in.encoder.accel.empty()) {
    auto t = table(in.encoder.accel, in.pos, "encoder.accel", diags);
    if (!t) return std::nullopt;
    p.accel = *t;
  }
  if (in.encoder.min) p.min = *in.encoder.min;
  if (in.encoder.max) p.max = *in.encoder.max;
  p.wrap = in.encoder.wrap;
  if (auto err = EncoderInput::validate(p)) {
    diags.error(in.pos, "encoder: " + *err);
    return std::nullopt;
  }
  return p;
}

// The datarefs an output's value is computed from: what moves the value it reads.
std::vector<DatarefId> output_deps(const obj8::AnimModel& m, const config::OutputSpec& spec, obj8::BlockIndex b,
                                   obj8::Vec3 axis) {
  switch (spec.source) {
    case config::OutputSource::rotation: return obj8::rotation_datarefs(m, b, axis);
    case config::OutputSource::translation: return obj8::frame_datarefs(m, b);
    case config::OutputSource::visible: return obj8::visibility_datarefs(m, b);
    case config::OutputSource::dataref: break;
  }
  return {};
}

}  // namespace

// The wiring of one panel, step by step: each step builds one kind of part, reports what
// cannot be built at the reference's FILE:LINE:COL, and leaves the rest to the next.
struct PanelRuntime::Builder {
  PanelRuntime& rt;
  const config::PanelConfig& cfg;
  Diagnostics& diags;
  std::map<std::string, std::uint32_t> device_index;  // device name -> devices_
  std::set<DatarefId> local;                            // written by a local input
  // Per aircraft of cfg.aircraft: the animations it replaces, name -> index in animations_.
  std::vector<std::map<std::string, std::uint32_t>> aircraft_animations;

  void devices();
  std::uint32_t bind_input(const config::ChannelRef& ref, std::uint32_t input, std::uint32_t role);
  void inputs();
  void animations();
  void sim_datarefs_of(const std::vector<DatarefId>& read);
  Output::Variant variant(const config::OutputSpec& spec, std::uint32_t animation) const;
  void outputs();
  std::unique_ptr<Output> output(const config::OutputSpec& spec);
  void text_outputs();
  void text_datarefs();
  const config::TextOutputSpec* text_output_showing(DatarefId id) const;
  void shared();
  void index();
};

// Devices: parse each family's settings, create the driver (nothing is opened yet).
void PanelRuntime::Builder::devices() {
  DriverContext ctx{rt.options_.epoch, rt.options_.recorder, rt.options_.memory};
  for (auto& parsed : parse_devices(cfg, diags)) {
    auto dev = std::make_unique<Device>();
    dev->runtime = &rt;
    dev->name = parsed.spec->name;
    dev->driver = create_driver(parsed, ctx, diags);
    if (!dev->driver) continue;
    device_index[dev->name] = static_cast<std::uint32_t>(rt.devices_.size());
    rt.devices_.push_back(std::move(dev));
  }
}

// The channel an input reads, bound on its device; the device's index, or kNone.
std::uint32_t PanelRuntime::Builder::bind_input(const config::ChannelRef& ref, std::uint32_t input, std::uint32_t role) {
  auto it = device_index.find(ref.device);
  if (it == device_index.end()) return kNone;  // the device itself failed (reported)
  Device& d = *rt.devices_[it->second];
  auto r = d.driver->bind_input(ref.channel);
  if (auto* err = std::get_if<std::string>(&r)) {
    diags.error(ref.pos, *err);
    return kNone;
  }
  auto ch = std::get<drivers::ChannelId>(r);
  if (d.routes.size() <= ch) {
    d.routes.resize(ch + 1);
    d.input_names.resize(ch + 1);
    d.raw.resize(ch + 1);
  }
  d.routes[ch].push_back({input, role});
  d.input_names[ch] = ref.channel;
  return it->second;
}

// An encoder's channel is one of its four roles: 0 a, 1 b, 2 up, 3 down.
static std::uint32_t encoder_role(const config::EncoderSpec& e, const config::ChannelRef& ch) {
  if (e.a && ch.text() == e.a->text()) return 0;
  if (e.b && ch.text() == e.b->text()) return 1;
  if (e.up && ch.text() == e.up->text()) return 2;
  return 3;
}

void PanelRuntime::Builder::inputs() {
  for (const auto& spec : cfg.inputs) {
    auto in = std::make_unique<Input>();
    in->spec = &spec;
    in->label = spec.from.empty() ? spec.to : spec.from.front().text();
    if (!spec.to.empty()) in->dataref = rt.names_->intern(spec.to);
    bool ok = true;
    switch (spec.kind) {
      case config::InputKind::axis:
        if (auto p = axis_params(spec, diags)) in->axis.emplace(std::move(*p));
        else ok = false;
        break;
      case config::InputKind::encoder:
        if (auto p = encoder_params(spec, diags)) in->encoder.emplace(std::move(*p));
        else ok = false;
        break;
      case config::InputKind::command:
        if (spec.hold) in->hold.emplace();
        break;
      default:
        if (auto p = switch_params(spec, diags)) in->toggle_or_switch.emplace(std::move(*p));
        else ok = false;
    }
    if (!ok) continue;
    const auto index = static_cast<std::uint32_t>(rt.inputs_.size());
    // A toggle or an encoder holds a state the sim may change (a click in the 3-D cockpit);
    // a momentary button, a selector or an axis is the hardware's position: the panel wins.
    in->follows_sim = in->dataref != kNoDataref && (spec.kind == config::InputKind::toggle || in->encoder);
    in->held = spec.kind == config::InputKind::toggle || spec.kind == config::InputKind::encoder;
    in->roles.emplace(static_cast<std::uint32_t>(spec.from.size()), in->held);
    for (std::uint32_t role = 0; role < spec.from.size(); ++role) {
      const std::uint32_t r = spec.kind == config::InputKind::encoder ? encoder_role(spec.encoder, spec.from[role]) : role;
      auto dev = bind_input(spec.from[role], index, r);
      if (dev != kNone) {
        auto& fed = rt.devices_[dev]->inputs;
        if (std::find(fed.begin(), fed.end(), index) == fed.end()) fed.push_back(index);
      }
    }
    if (in->dataref != kNoDataref) local.insert(in->dataref);
    rt.inputs_.push_back(std::move(in));
  }
}

// Animations: one combined model, one evaluator.
void PanelRuntime::Builder::animations() {
  rt.model_ = std::make_unique<obj8::AnimModel>();
  for (const auto& spec : cfg.animations) {
    auto a = std::make_unique<Animation>();
    a->spec = &spec;
    a->base = obj8::append_model(*rt.model_, *spec.model);
    rt.animations_.push_back(std::move(a));
  }
  // Every aircraft's replacements are in the one model too: a switch evaluates nothing anew.
  for (const auto& aircraft : cfg.aircraft) {
    auto& by_name = aircraft_animations.emplace_back();
    for (const auto& spec : aircraft.animations) {
      auto a = std::make_unique<Animation>();
      a->spec = &spec;
      a->base = obj8::append_model(*rt.model_, *spec.model);
      by_name[spec.name] = static_cast<std::uint32_t>(rt.animations_.size());
      rt.animations_.push_back(std::move(a));
    }
  }
  rt.evaluator_ = std::make_unique<obj8::Evaluator>(*rt.model_);
  rt.outputs_of_block_.resize(rt.model_->blocks.size());
  rt.bus_.resize(rt.names_->size());
  rt.sim_sourced_.assign(rt.names_->size(), 0);
}

// What an output or a text reads and no local input writes comes from the sim.
void PanelRuntime::Builder::sim_datarefs_of(const std::vector<DatarefId>& read) {
  for (auto id : read) {
    if (local.count(id)) continue;
    if (id >= rt.sim_sourced_.size()) rt.sim_sourced_.resize(id + 1, 0);
    rt.sim_sourced_[id] = 1;
  }
}

// What an output reads of animation `a`: its block, axis (the output's, else the block's own),
// the rotation query and the datarefs that move it.
PanelRuntime::Output::Variant PanelRuntime::Builder::variant(const config::OutputSpec& spec, std::uint32_t a) const {
  Output::Variant v;
  v.animation = a;
  v.block = rt.animations_[a]->block();
  if (spec.axis) v.axis = *spec.axis;
  else if (auto ax = spec.source == config::OutputSource::translation ? obj8::moving_translation_axis(*rt.model_, v.block)
                                                                     : rt.evaluator_->default_axis(v.block))
    v.axis = *ax;
  v.rotation = rt.evaluator_->rotation_query(v.block, v.axis);
  v.deps = output_deps(*rt.model_, spec, v.block, v.axis);
  return v;
}

// Every dataref any of the output's animations reads (each aircraft's too).
static std::vector<DatarefId> every_dep(const PanelRuntime::Output& out) {
  if (out.variants.empty()) return out.deps;
  std::set<DatarefId> all;
  for (const auto& v : out.variants) all.insert(v.deps.begin(), v.deps.end());
  return {all.begin(), all.end()};
}

// One output: its chain, what it reads, its device channel; nullptr when it cannot be built.
std::unique_ptr<PanelRuntime::Output> PanelRuntime::Builder::output(const config::OutputSpec& spec) {
  OutputParams p;
  auto cal = table(spec.calibrate, spec.pos, "calibrate", diags);
  if (!cal) return nullptr;
  p.calibrate = *cal;
  p.slew = spec.slew;
  p.deadband = spec.deadband;
  if (spec.limits) p.limits = std::array<double, 2>{spec.limits->first, spec.limits->second};
  p.park = spec.park;
  if (auto err = OutputChain::validate(p)) {
    diags.error(spec.pos, "output " + spec.to.text() + ": " + *err);
    return nullptr;
  }
  auto out = std::make_unique<Output>(std::move(p));
  out->spec = &spec;
  out->label = spec.from_text + " -> " + spec.to.text();
  if (spec.threshold) out->threshold.emplace(*spec.threshold, spec.lit_below, spec.hysteresis);
  out->plain = !spec.threshold && !spec.off_when_parked;
  if (spec.source == config::OutputSource::dataref) {
    out->dataref = rt.names_->intern(spec.dataref);
    out->deps = {out->dataref};
  } else {
    std::uint32_t animation = kNone;
    for (std::uint32_t i = 0; i < cfg.animations.size(); ++i)
      if (rt.animations_[i]->spec->name == spec.animation) animation = i;
    out->variants.push_back(variant(spec, animation));
    out->variant_of.assign(cfg.aircraft.size(), 0);
    for (std::size_t k = 0; k < cfg.aircraft.size(); ++k)
      if (auto it = aircraft_animations[k].find(spec.animation); it != aircraft_animations[k].end()) {
        out->variant_of[k] = static_cast<std::uint32_t>(out->variants.size());
        out->variants.push_back(variant(spec, it->second));
      }
    out->use(0);
    if (out->variants.size() == 1) {
      out->variants.clear();  // no aircraft changes it
      out->variant_of.clear();
    } else {
      out->variant = kNone;  // the default's fields stand in, unused: at park until the aircraft is known
      out->awaiting_aircraft = true;
    }
  }
  auto it = device_index.find(spec.to.device);
  if (it == device_index.end()) return nullptr;
  auto r = rt.devices_[it->second]->driver->bind_output(spec.to.channel);
  if (auto* err = std::get_if<std::string>(&r)) {
    diags.error(spec.to.pos, *err);
    return nullptr;
  }
  out->device = it->second;
  out->channel = std::get<drivers::ChannelId>(r);
  for (auto id : every_dep(*out)) out->sim_dependent = out->sim_dependent || !local.count(id);
  return out;
}

void PanelRuntime::Builder::outputs() {
  for (const auto& spec : cfg.outputs) {
    auto out = output(spec);
    if (!out) continue;
    sim_datarefs_of(every_dep(*out));
    const auto index = static_cast<std::uint32_t>(rt.outputs_.size());
    if (out->variants.empty() && out->animation != kNone) rt.outputs_of_block_[out->block].push_back(index);
    for (const auto& v : out->variants) {
      auto& of = rt.outputs_of_block_[v.block];
      if (std::find(of.begin(), of.end(), index) == of.end()) of.push_back(index);
    }
    rt.outputs_.push_back(std::move(out));
  }
}

// Text outputs: bound like the others; their writes are flushed with the numeric outputs'.
void PanelRuntime::Builder::text_outputs() {
  TextOutputs::Devices text_devices{
      [this](const std::string& n) -> std::optional<std::uint32_t> {
        auto it = device_index.find(n);
        return it == device_index.end() ? std::nullopt : std::optional<std::uint32_t>(it->second);
      },
      [r = &rt](std::uint32_t d) { return r->devices_[d]->driver.get(); },
      [r = &rt](std::uint32_t d) { r->mark_written(d); }};
  rt.text_ = TextOutputs::build(cfg, *rt.names_, rt.bus_, rt.texts_, rt.fresh_, text_devices, diags);
  sim_datarefs_of(rt.text_->datarefs());
  text_datarefs();
}

// The datarefs shown as text (%s: X-Plane's byte datarefs) come from the sim as texts; one is
// never also a number (a byte dataref read as a float is its first byte).
void PanelRuntime::Builder::text_datarefs() {
  rt.text_length_.assign(rt.names_->size(), 0);
  const auto shown_as_numbers = rt.text_->number_datarefs();
  std::set<DatarefId> numbers(shown_as_numbers.begin(), shown_as_numbers.end());
  for (const auto& out : rt.outputs_)
    for (auto id : every_dep(*out)) numbers.insert(id);
  for (const auto& [id, length] : rt.text_->text_datarefs()) {
    const auto& name = rt.names_->name(id);
    const auto* spec = text_output_showing(id);
    if (local.count(id)) {
      diags.error(spec->pos, "outputs: " + name + " is shown as text (%s), but an input writes it: inputs write numbers",
                  "show it with a number format (e.g. %g), or show X-Plane's text dataref");
      continue;
    }
    if (numbers.count(id)) {
      diags.error(spec->pos, "outputs: " + name + " is shown as text (%s) here and read as a number elsewhere",
                  "a byte dataref is a text: show it with %s everywhere, and a number dataref with a number format");
      continue;
    }
    rt.text_length_[id] = length;
  }
  rt.texts_.resize(rt.names_->size());
}

const config::TextOutputSpec* PanelRuntime::Builder::text_output_showing(DatarefId id) const {
  for (const auto& spec : cfg.text_outputs)
    for (const auto& f : spec.text.fields)
      if (f.format.text() && rt.names_->find(f.dataref) == id) return &spec;
  return &cfg.text_outputs.front();
}

// share: { mqtt }: the local datarefs this panel gives, and those it reads and takes from the
// other panels (no longer the sim's).
void PanelRuntime::Builder::shared() {
  auto named = [](const std::vector<std::string>& patterns, const std::string& name) {
    return std::any_of(patterns.begin(), patterns.end(), [&](const auto& p) { return mqtt::matches(p, name); });
  };
  const auto& o = rt.options_;
  rt.give_of_.assign(rt.names_->size(), kNone);
  for (DatarefId id = 0; id < rt.names_->size(); ++id) {
    const auto& name = rt.names_->name(id);
    if (local.count(id) && named(o.share_publish, name)) {
      rt.give_of_[id] = static_cast<std::uint32_t>(rt.gives_.size());
      rt.gives_.push_back(id);
    } else if (!local.count(id) && id < rt.sim_sourced_.size() && rt.sim_sourced_[id] && !rt.is_text(id) &&
               named(o.share_subscribe, name)) {
      rt.takes_.push_back(id);
      rt.sim_sourced_[id] = 0;
    }
  }
}

// What the hot path looks up: who reads each dataref, who follows the sim, which channels
// only axes read (a batch keeps their last sample), and the freshness sources.
void PanelRuntime::Builder::index() {
  const auto n = rt.names_->size();
  rt.bus_.resize(n);
  rt.sim_sourced_.resize(n, 0);
  rt.text_length_.resize(n, 0);
  rt.texts_.resize(n);
  rt.readers_.resize(n);
  rt.awaiting_value_.assign(n, 0);
  for (std::uint32_t o = 0; o < rt.outputs_.size(); ++o) {
    const auto& out = *rt.outputs_[o];
    for (auto id : every_dep(out)) rt.readers_.add(id, {DatarefReaders::Kind::output, out.animation == kNone, o});
  }
  for (std::uint32_t i = 0; i < rt.text_->size(); ++i)
    for (auto id : rt.text_->fields(i)) rt.readers_.add(id, {DatarefReaders::Kind::text, true, i});
  rt.touched_flag_.assign(rt.outputs_.size(), 0);
  rt.follower_.assign(n, kNone);
  for (std::uint32_t i = 0; i < rt.inputs_.size(); ++i)
    if (rt.inputs_[i]->follows_sim) rt.follower_[rt.inputs_[i]->dataref] = i;
  rt.touched_.reserve(rt.outputs_.size());
  rt.written_devices_.reserve(rt.devices_.size());
  for (auto& d : rt.devices_) {
    d->last_in_batch.assign(d->routes.size(), 0);
    d->foldable.assign(d->routes.size(), 0);
    for (std::size_t ch = 0; ch < d->routes.size(); ++ch) {
      bool axes = !d->routes[ch].empty();
      for (const auto& r : d->routes[ch]) axes = axes && rt.inputs_[r.input]->axis.has_value();
      d->foldable[ch] = axes;
    }
  }
  // What the panel uses: written by an input or read by an output (from the sim or not). An
  // .obj's other blocks read datarefs no output asks for: they are interned, never shown.
  std::vector<char> taken(n, 0);
  for (auto id : rt.takes_) taken[id] = 1;
  for (DatarefId id = 0; id < n; ++id)
    if (local.count(id) || rt.sim_sourced_[id] || taken[id]) rt.used_datarefs_.push_back(id);
  rt.wire_freshness();
}

std::unique_ptr<PanelRuntime> PanelRuntime::build(const config::PanelConfig& panel, boost::asio::io_context& loop,
                                                  Options options, Diagnostics& diags) {
  std::unique_ptr<PanelRuntime> rt(new PanelRuntime());
  rt->loop_ = &loop;
  rt->options_ = std::move(options);
  rt->sim_live_ = !rt->options_.sim_link;
  rt->panel_ = std::make_shared<const config::PanelConfig>(panel);
  rt->names_ = rt->panel_->datarefs;
  const auto errors = diags.error_count();
  Builder b{*rt, *rt->panel_, diags, {}, {}, {}};
  b.devices();
  b.inputs();
  b.animations();
  b.outputs();
  b.text_outputs();
  b.shared();
  b.index();
  if (diags.error_count() > errors) return nullptr;
  return rt;
}

}  // namespace pb::daemon
