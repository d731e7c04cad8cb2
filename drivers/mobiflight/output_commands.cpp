#include "drivers/mobiflight/output_commands.hpp"

#include <algorithm>
#include <cmath>

#include "drivers/mobiflight/protocol.hpp"
#include "io/lcd_text.hpp"
#include "io/segment_text.hpp"

namespace pb::mobiflight {

drivers::BindResult OutputCommands::bind(const ChannelSpec& spec) {
  for (std::size_t i = 0; i < outs_.size(); ++i)
    if (outs_[i].spec == spec) return static_cast<drivers::ChannelId>(i);
  outs_.push_back({spec, std::nullopt, std::nullopt, std::nullopt, false, false, false});
  if (spec.kind == DeviceKind::lcd) screens_[spec.name];
  return static_cast<drivers::ChannelId>(outs_.size() - 1);
}

bool OutputCommands::set(drivers::ChannelId id, double v) {
  if (id >= outs_.size() || !std::isfinite(v)) return false;
  Out& o = outs_[id];
  if (o.spec.text || o.spec.kind == DeviceKind::lcd) return false;
  if (o.spec.role == Role::reset || o.spec.role == Role::zero) {
    const bool high = v >= 0.5;
    if (high && !o.high) o.pending = true;
    o.high = high;
    return true;
  }
  if (o.value == v && !o.text) return true;
  o.value = v;
  o.text.reset();
  o.dirty = true;
  return true;
}

bool OutputCommands::set_text(drivers::ChannelId id, std::string_view text) {
  if (id >= outs_.size()) return false;
  Out& o = outs_[id];
  if (!o.spec.text) return false;
  if (o.spec.kind == DeviceKind::lcd) {
    Screen& s = screens_[o.spec.name];
    if (o.spec.role == Role::line) {
      if (s.lines.size() <= static_cast<std::size_t>(o.spec.sub)) s.lines.resize(static_cast<std::size_t>(o.spec.sub) + 1);
      if (s.lines[static_cast<std::size_t>(o.spec.sub)] == text && s.written) return true;
      s.lines[static_cast<std::size_t>(o.spec.sub)] = std::string(text);
    } else {
      std::vector<std::string> lines;
      for (std::string_view t = text;;) {
        const auto nl = t.find('\n');
        lines.emplace_back(t.substr(0, nl));
        if (nl == std::string_view::npos) break;
        t.remove_prefix(nl + 1);
      }
      if (s.lines == lines && s.written) return true;
      s.lines = std::move(lines);
    }
    s.written = true;
    s.dirty = true;
    return true;
  }
  if (o.text == text) return true;
  o.text = std::string(text);
  o.value.reset();
  o.dirty = true;
  return true;
}

std::string OutputCommands::place_all(const BoardConfig& config, const std::optional<std::vector<BoardEntry>>& entries) {
  std::string problems;
  for (auto& o : outs_) {
    std::string why;
    o.place = place(o.spec, config, entries, &why);
    if (!o.place) problems += (problems.empty() ? "" : "; ") + why;
    if (o.spec.kind == DeviceKind::lcd) screens_[o.spec.name].place = o.place;
  }
  speeds_.clear();
  if (entries)
    for (const auto& e : *entries)
      if (kind_of(e.type) == DeviceKind::stepper && (e.speed || e.accel))
        if (auto f = config.find(DeviceKind::stepper, e.name))
          speeds_.push_back({f->index, {e.speed.value_or(400), e.accel.value_or(800)}});  // the firmware's defaults
  return problems;
}

void OutputCommands::mark_all_dirty(const std::optional<std::vector<BoardEntry>>&) {
  for (auto& o : outs_)
    if (o.value || o.text) o.dirty = true;
  for (auto& [name, s] : screens_)
    if (s.written) s.dirty = true;
}

void OutputCommands::segment_command(std::string& out, const Out& o) {
  const int digits = o.place->digits;
  const std::string text = o.text ? *o.text : fit_number(*o.value, digits);
  SegmentImage img = segment_image(text, digits);
  if (!o.text && text.empty()) img = segment_image(std::string(static_cast<std::size_t>(digits) + 1, '8'), digits);  // too big: dashes
  // The firmware fills the digits of `mask` from the highest: glyph i -> digit (digits-1-i).
  int points = 0;
  for (int i = 0; i < digits; ++i)
    if (img.points & (1u << i)) points |= 1 << (digits - 1 - i);
  set_module(out, o.place->index, o.spec.sub, img.glyphs, points, (1 << digits) - 1);
}

std::size_t OutputCommands::take_commands(std::string& out) {
  std::size_t n = 0;
  for (const auto& [index, sa] : speeds_) {
    set_stepper_speed_accel(out, index, sa.first, sa.second);
    ++n;
  }
  speeds_.clear();
  for (auto& o : outs_) {
    if (!o.place) continue;
    const int index = o.place->index;
    if (o.pending) {
      o.pending = false;
      if (o.spec.role == Role::reset) reset_stepper(out, index);
      else set_zero_stepper(out, index);
      ++n;
      continue;
    }
    if (!o.dirty || o.spec.kind == DeviceKind::lcd) continue;
    o.dirty = false;
    const double v = o.value.value_or(0);
    switch (o.spec.kind) {
      case DeviceKind::output:
        set_pin(out, index, static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255)));
        break;
      case DeviceKind::servo:
        set_servo(out, index, static_cast<int>(std::lround(std::clamp(v, 0.0, 180.0))));
        break;
      case DeviceKind::stepper:
        set_stepper(out, index, static_cast<long>(std::llround(std::clamp(v, -2.0e9, 2.0e9))));
        break;
      case DeviceKind::segment:
        if (o.spec.role == Role::brightness) {
          const int b = static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 16));
          for (int m = 0; m < o.place->modules; ++m) set_module_brightness(out, index, m, b);
        } else {
          segment_command(out, o);
        }
        break;
      case DeviceKind::outputshifter:
        set_shift_register_pins(out, index, std::to_string(o.spec.sub), v >= 0.5);
        break;
      default: continue;
    }
    ++n;
  }
  for (auto& [name, s] : screens_) {
    if (!s.dirty || !s.place) continue;
    s.dirty = false;
    std::string image;
    for (int line = 0; line < s.place->lines; ++line)
      image += lcd_line(static_cast<std::size_t>(line) < s.lines.size() ? s.lines[static_cast<std::size_t>(line)] : "", s.place->columns);
    // The firmware keeps kMaxCommandBytes of a command: escaped ',', ';' and '/' cost a byte
    // each; beyond the room they become spaces (from the end) rather than cut the screen.
    const std::size_t head = 4 + std::to_string(s.place->index).size();  // "25,I,"
    for (std::size_t i = image.size(); i-- > 0 && head + image.size() + escapes_needed(image) > kMaxCommandBytes;)
      if (escapes_needed(std::string_view(&image[i], 1))) image[i] = ' ';
    set_lcd(out, s.place->index, image);
    ++n;
  }
  return n;
}

}  // namespace pb::mobiflight
