#include "drivers/gpio/gpio_channels.hpp"

#include "config/yaml_reader.hpp"

namespace pb::gpio {

using drivers::Direction;

namespace {
std::string bias_text(Bias b) { return b == Bias::as_is ? "" : std::string(", ") + to_string(b); }
std::string low_text(bool active_low) { return active_low ? ", active low" : ""; }
std::string ms_text(std::chrono::microseconds d) {
  return std::to_string(d.count() / 1000) + (d.count() % 1000 ? "." + std::to_string(d.count() % 1000 / 100) : "") + " ms";
}
}  // namespace

drivers::ChannelInfo GpioChannel::info() const {
  return {name, kind == Kind::output ? Direction::output : Direction::input, detail};
}

GpioChannels::GpioChannels(std::string device, const GpioSettings& s) : device_(std::move(device)) {
  for (std::size_t i = 0; i < s.inputs.size(); ++i) {
    const auto& in = s.inputs[i];
    channels_.push_back({in.channel, GpioChannel::Kind::input, i, 0, 0,
                         "line " + in.line.text() + bias_text(in.bias) + low_text(in.active_low) + ", debounce " +
                             ms_text(in.debounce) + "; 0/1"});
  }
  for (std::size_t m = 0; m < s.matrices.size(); ++m) {
    const auto& mx = s.matrices[m];
    key_base_.push_back(channels_.size());
    key_columns_.push_back(mx.columns.size());
    for (std::size_t r = 0; r < mx.rows.size(); ++r)
      for (std::size_t c = 0; c < mx.columns.size(); ++c)
        channels_.push_back({matrix_key_channel(mx.name, r, c), GpioChannel::Kind::key, m, r, c,
                             "matrix key: row line " + mx.rows[r].text() + ", column line " + mx.columns[c].text() +
                                 low_text(mx.active_low) + "; 0/1"});
    matrix_summaries_.push_back(mx.name + ".R.C (R 0.." + std::to_string(mx.rows.size() - 1) + ", C 0.." +
                                std::to_string(mx.columns.size() - 1) + ")");
  }
  output_base_ = channels_.size();
  for (std::size_t o = 0; o < s.outputs.size(); ++o) {
    const auto& out = s.outputs[o];
    channels_.push_back({out.channel, GpioChannel::Kind::output, o, 0, 0,
                         "line " + out.line.text() + low_text(out.active_low) + (out.open_drain ? ", open drain" : "") +
                             "; on when >= 0.5"});
  }
}

std::string GpioChannels::valid(Direction direction) const {
  std::string out;
  const auto add = [&](const std::string& s) { out += (out.empty() ? "" : ", ") + s; };
  for (const auto& c : channels_)
    if (c.kind == GpioChannel::Kind::input && direction == Direction::input) add(c.name);
  if (direction == Direction::input)
    for (const auto& m : matrix_summaries_) add(m);
  for (const auto& c : channels_)
    if (c.kind == GpioChannel::Kind::output && direction == Direction::output) add(c.name);
  return out.empty() ? "none" : out;
}

drivers::BindResult GpioChannels::bind(std::string_view channel, Direction direction) const {
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const auto& c = channels_[i];
    if (c.name != channel) continue;
    if (c.info().direction == direction) return static_cast<drivers::ChannelId>(i);
    const bool in = direction == Direction::input;
    return "device '" + device_ + "' (gpio): channel '" + std::string(channel) + "' is declared as " +
           (in ? "an output" : "an input") + ", not " + (in ? "an input" : "an output") + "; " + (in ? "inputs: " : "outputs: ") +
           valid(direction);
  }
  std::vector<std::string> names;
  for (const auto& c : channels_)
    if (c.info().direction == direction) names.push_back(c.name);
  const bool in = direction == Direction::input;
  return "device '" + device_ + "' (gpio) has no " + (in ? "input" : "output") + " channel '" + std::string(channel) + "'" +
         config::did_you_mean(channel, names) + "; " + (in ? "inputs: " : "outputs: ") + valid(direction);
}

}  // namespace pb::gpio
