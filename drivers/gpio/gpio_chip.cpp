#include "drivers/gpio/gpio_chip.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <system_error>

#include "drivers/gpio/gpio_chip_native.hpp"
#include "core/diag/plural.hpp"

namespace pb::gpio {

namespace {

std::optional<unsigned> as_number(std::string_view s) {
  unsigned v = 0;
  if (s.empty()) return std::nullopt;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

// "gpiochip0 [pinctrl-bcm2835] 54 lines, gpiochip1 [...]", or "none".
std::string chips_present() {
  std::string out;
  try {
    for (const auto& c : gpiod::make_chip_iter())
      out += (out.empty() ? "" : ", ") + c.name() + " [" + c.label() + "] " + count_of(c.num_lines(), "line");
  } catch (const std::exception&) {
    // No /dev or no permission to list it: nothing to name.
  }
  return out.empty() ? "none" : out;
}

gpiod::chip open_native(const std::string& spec) {
  if (spec.starts_with("/")) return gpiod::chip(spec, gpiod::chip::OPEN_BY_PATH);
  if (as_number(spec)) return gpiod::chip(spec, gpiod::chip::OPEN_BY_NUMBER);
  if (spec.starts_with("gpiochip") && as_number(std::string_view(spec).substr(8)))
    return gpiod::chip(spec, gpiod::chip::OPEN_BY_NAME);
  return gpiod::chip(spec, gpiod::chip::OPEN_BY_LABEL);
}

}  // namespace

std::string gpio_error_text(const std::exception& e) {
  if (const auto* s = dynamic_cast<const std::system_error*>(&e)) return s->code().message();
  return e.what();
}

GpioChip GpioChip::open(const std::string& spec) {
  gpiod::chip c;
  try {
    c = open_native(spec);
  } catch (const std::exception& e) {
    throw GpioError("GPIO chip '" + spec + "' not found (" + gpio_error_text(e) + "); chips present: " + chips_present());
  }
  if (!c) throw GpioError("GPIO chip '" + spec + "' not found; chips present: " + chips_present());
  GpioChip out;
  out.impl_ = std::make_shared<Impl>();
  auto& i = *out.impl_;
  i.chip = std::move(c);
  i.name = i.chip.name();
  i.label = i.chip.label();
  i.path = "/dev/" + i.name;
  i.num_lines = i.chip.num_lines();
  struct stat st {};
  if (::stat(i.path.c_str(), &st) == 0) i.rdev = st.st_rdev;
  return out;
}

const std::string& GpioChip::name() const { return impl_->name; }
const std::string& GpioChip::label() const { return impl_->label; }
const std::string& GpioChip::path() const { return impl_->path; }
unsigned GpioChip::num_lines() const { return impl_->num_lines; }
std::string GpioChip::describe() const { return impl_->name + " (" + impl_->label + ")"; }

std::vector<LineInfo> GpioChip::lines() const {
  std::vector<LineInfo> out;
  for (unsigned o = 0; o < impl_->num_lines; ++o) {
    LineInfo li;
    li.offset = o;
    try {
      auto l = impl_->chip.get_line(o);
      li.name = l.name();
      li.consumer = l.consumer();
      li.used = l.is_used();
    } catch (const std::exception&) {
      // A line whose info cannot be read is listed by offset only.
    }
    out.push_back(std::move(li));
  }
  return out;
}

std::string GpioChip::line_names() const {
  std::string out;
  for (const auto& l : lines())
    if (!l.name.empty()) out += (out.empty() ? "" : ", ") + l.name;
  if (out.empty())
    return "offsets 0.." + std::to_string(impl_->num_lines == 0 ? 0 : impl_->num_lines - 1) + " (the chip names no lines)";
  return out;
}

unsigned GpioChip::resolve(std::string_view line) const {
  if (auto n = as_number(line)) {
    if (*n >= impl_->num_lines)
      throw GpioError("line " + std::string(line) + " is not on chip " + describe() + ": it has offsets 0.." +
                      std::to_string(impl_->num_lines == 0 ? 0 : impl_->num_lines - 1));
    return *n;
  }
  for (const auto& l : lines())
    if (l.name == line) return l.offset;
  throw GpioError("no line named '" + std::string(line) + "' on chip " + describe() + "; lines: " + line_names());
}

bool GpioChip::present() const {
  if (!impl_) return false;
  struct stat st {};
  if (::stat(impl_->path.c_str(), &st) != 0) return false;
  return impl_->rdev == 0 || st.st_rdev == impl_->rdev;
}

// ---- OutputLines ----------------------------------------------------------------------------

struct OutputLines::Impl {
  GpioChip chip;
  std::vector<OutputLine> specs;
  std::vector<unsigned> offsets;
  std::vector<bool> values;
  // v1 takes one set of flags per request: push-pull, open-drain and open-source lines are
  // separate requests.
  // Active-low is applied here, so it may differ line by line within one request.
  struct Group {
    gpiod::line_bulk bulk;
    std::vector<std::size_t> members;  // indexes into specs
  };
  std::vector<Group> groups;

  int physical(std::size_t i, bool on) const { return (on != specs[i].active_low) ? 1 : 0; }

  void apply(const Group& g) {
    std::vector<int> v;
    for (auto i : g.members) v.push_back(physical(i, values[i]));
    try {
      g.bulk.set_values(v);
    } catch (const std::exception& e) {
      throw GpioError("setting output lines on chip " + chip.describe() + ": " + gpio_error_text(e));
    }
  }
};

OutputLines OutputLines::request(const GpioChip& chip, const std::vector<OutputLine>& lines, const std::string& consumer) {
  if (!chip) throw GpioError("OutputLines::request: no chip");
  OutputLines out;
  out.impl_ = std::make_shared<Impl>();
  auto& i = *out.impl_;
  i.chip = chip;
  i.specs = lines;
  for (const auto& l : lines) {
    const unsigned off = chip.resolve(l.line);
    if (std::find(i.offsets.begin(), i.offsets.end(), off) != i.offsets.end())
      throw GpioError("line " + l.line + " (offset " + std::to_string(off) + ") of chip " + chip.describe() +
                      " is requested twice");
    i.offsets.push_back(off);
    i.values.push_back(l.initial);
  }
  const auto drive = [](const OutputLine& l) { return l.open_drain ? 1 : l.open_source ? 2 : 0; };
  for (std::size_t k = 0; k < lines.size(); ++k)
    if (lines[k].open_drain && lines[k].open_source)
      throw GpioError("line " + lines[k].line + " of chip " + chip.describe() + ": open_drain and open_source exclude each other");
  for (int kind : {0, 1, 2}) {
    Impl::Group g;
    std::vector<int> initial;
    for (std::size_t k = 0; k < lines.size(); ++k)
      if (drive(lines[k]) == kind) {
        g.members.push_back(k);
        g.bulk.append(native(chip).get_line(i.offsets[k]));
        initial.push_back(i.physical(k, lines[k].initial));
      }
    if (g.members.empty()) continue;
    gpiod::line_request req{consumer, gpiod::line_request::DIRECTION_OUTPUT, {}};
    if (kind == 1) req.flags = gpiod::line_request::FLAG_OPEN_DRAIN;
    if (kind == 2) req.flags = gpiod::line_request::FLAG_OPEN_SOURCE;
    try {
      g.bulk.request(req, initial);
    } catch (const std::exception& e) {
      // Name the line that is busy, and who holds it, when the kernel says so.
      std::string who;
      for (auto k : g.members) {
        auto l = native(chip).get_line(i.offsets[k]);
        if (l.is_used()) who += (who.empty() ? "" : "; ") + std::string("line ") + lines[k].line + " is used by '" + l.consumer() + "'";
      }
      std::string names;
      for (auto k : g.members) names += (names.empty() ? "" : ", ") + lines[k].line;
      throw GpioError(std::string(g.members.size() == 1 ? "cannot request output line " : "cannot request output lines ") +
                      names + " of chip " + chip.describe() + ": " + gpio_error_text(e) + (who.empty() ? "" : " (" + who + ")"));
    }
    i.groups.push_back(std::move(g));
  }
  return out;
}

std::size_t OutputLines::size() const { return impl_ ? impl_->specs.size() : 0; }
unsigned OutputLines::offset(std::size_t index) const { return impl_->offsets.at(index); }
const std::vector<bool>& OutputLines::values() const { return impl_->values; }

void OutputLines::set(std::size_t index, bool on) {
  auto& i = *impl_;
  i.values.at(index) = on;
  // A v1 request is one handle whose "set values" takes every line of the request, in order
  // (libgpiod's single-line set writes the first slot): so the whole group is set, with the
  // others at their current values.
  for (const auto& g : i.groups)
    if (std::find(g.members.begin(), g.members.end(), index) != g.members.end()) return i.apply(g);
}

void OutputLines::set_values(const std::vector<bool>& on) {
  auto& i = *impl_;
  if (on.size() != i.specs.size())
    throw GpioError("set_values: " + count_of(on.size(), "value") + " for " + count_of(i.specs.size(), "line"));
  i.values = on;
  for (const auto& g : i.groups) i.apply(g);
}

void OutputLines::release() {
  if (!impl_) return;
  for (auto& g : impl_->groups) {
    try {
      g.bulk.release();
    } catch (const std::exception&) {
      // The chip is gone: nothing left to give back.
    }
  }
  impl_.reset();
}

}  // namespace pb::gpio
