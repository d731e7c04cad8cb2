#pragma once
// The typed panel file (one YAML file per panel). load_panel() reads and validates everything
// except each device's own settings, which belong to its driver family and are kept as YAML
// nodes for the daemon's driver registry to read (config/ does not know the drivers).
//
// Every element keeps the SourcePos it came from, so that errors found later (a channel the
// device does not have, a dataref with two writers) still point at FILE:LINE:COL.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dataref/dataref_table.hpp"
#include "diag/diagnostic.hpp"
#include "io/text_format.hpp"
#include "obj8/animation.hpp"

namespace pb::config {

using Points = std::vector<std::pair<double, double>>;

struct ChannelRef {  // "device/channel"
  std::string device;
  std::string channel;
  SourcePos pos;
  std::string text() const { return device + "/" + channel; }
};

struct DeviceSpec {
  std::string name;
  std::string driver;
  YAML::Node settings;  // the device's whole mapping (driver: included)
  SourcePos pos;
};

enum class InputKind { axis, momentary, toggle, multi, hysteresis, encoder, command };
const char* to_string(InputKind k);

struct AxisSpec {
  Points calibrate;            // raw -> value; empty: raw passes through
  bool invert = false;
  double deadzone = 0;         // centre deadzone, in calibrated units (total width)
  double deadzone_ends = 0;    // at each end, in calibrated units
  std::optional<double> centre;
  double curve = 1;            // response exponent (1 = linear)
  Points curve_table;          // or a piecewise table applied after the deadzones
  double smooth = 0;           // first-order filter time constant, seconds
  double min_change = 0;       // changes smaller than this are not published
};

struct EncoderSpec {
  std::optional<ChannelRef> a, b, up, down;
  int transitions = 4;         // quadrature transitions per detent: 1, 2 or 4
  double step = 1;
  Points accel;                // [[detents_per_second, multiplier], ...]
  std::optional<double> min, max;
  bool wrap = false;
};

struct InputSpec {
  InputKind kind = InputKind::axis;
  SourcePos pos;
  std::vector<ChannelRef> from;  // axis/switches: one; multi: one per position
  std::string to;                // dataref (empty for kind command)
  SourcePos to_pos;
  std::string command;           // kind command: X-Plane command sent on press
  SourcePos command_pos;
  bool hold = false;             // kind command: held while pressed (the Web API), not fired once
  SourcePos hold_pos;
  AxisSpec axis;
  EncoderSpec encoder;
  double on = 1, off = 0;        // momentary/toggle/hysteresis values
  std::vector<double> values;    // multi: value per position
  double none_value = 0;         // multi: no position active
  double hysteresis_lo = 0, hysteresis_hi = 0;
};

struct AnimationSpec {
  std::string name;
  SourcePos pos;
  std::string source_file;                  // the .obj path, or the panel file for `anim:`
  std::shared_ptr<const obj8::AnimModel> model;
  obj8::BlockIndex block = obj8::kNoBlock;  // the selected block
  // Where a snippet's text stands (its model's lines are the panel file's already): a block
  // scalar's first column (snippet column c is file column c + snippet_column - 1), or 0 for a
  // quoted snippet (every line of it stands at snippet_pos).
  int snippet_column = 0;
  SourcePos snippet_pos;
};

enum class OutputSource { rotation, translation, visible, dataref };
const char* to_string(OutputSource s);

struct OutputSpec {
  SourcePos pos;
  std::string from_text;
  SourcePos from_pos, calibrate_pos, limits_pos;
  OutputSource source = OutputSource::rotation;
  std::string animation;                    // index into PanelConfig::animations by name
  std::optional<obj8::Vec3> axis;           // rotation/translation axis; rotation default: the block's
  std::string dataref;                      // source dataref
  ChannelRef to;
  Points calibrate;                         // from units -> device units; empty: identity
  std::optional<std::pair<double, double>> limits;  // device units, never crossed
  double slew = 0;                          // from units per second; 0 = no limit
  double deadband = 0;                      // from units
  std::optional<double> park;               // from units; none: the output holds (never moved to a guess)
  bool hold_when_stale = false;             // on_stale: hold instead of park
  bool off_when_parked = false;             // the device stops driving it once parked
  double off_delay = 0.5;                   // seconds at park before that (the servo gets there)
  // A lamp from a level: `threshold: L` makes the value 1 at or above L, 0 below (the other
  // way round with `lit_when: below`); `hysteresis: H` keeps it lit until L - H (or L + H).
  std::optional<double> threshold;
  bool lit_below = false;
  double hysteresis = 0;
};

// `web: { listen, token_file, read_only }`: the web console (daemon/web). Off without it (and
// without `run --web`).
struct WebSpec {
  std::string host = "127.0.0.1";  // loopback unless asked: any other address needs the token
  std::uint16_t port = 8088;       // 0: the system picks one (logged)
  std::optional<std::string> token_file;  // default: the service's state directory
  bool read_only = false;          // look, never change (no test mode, no save)
  double test_idle = 60;           // seconds a test with no move from its page lasts
  SourcePos pos;
};
inline constexpr std::uint16_t kDefaultWebPort = 8088;
// "[ADDR:]PORT" (ADDR an IPv4 address, or an IPv6 one in brackets; default 127.0.0.1): the host
// and port, or nullopt with `error` saying what would be valid.
std::optional<std::pair<std::string, std::uint16_t>> parse_listen(std::string_view text, std::string* error);

// The longest stop budget a panel may ask for: systemd/panelbridge@.service's TimeoutStopSec
// covers it plus the longest off_delay (10 s) with room to spare.
inline constexpr double kMaxStopWithin = 30.0;

// A text output: datarefs shown as text on a display channel (a 7-segment module, an LCD line),
// an `outputs:` entry with `format:`. Either `from: DATAREF` and a printf format ("%07.3f"),
// or a template of `{DATAREF:FORMAT}` fields (a list of them: one line each). While a value it
// reads is unknown or stale its field shows dashes (or the whole text is `park:`).
struct TextOutputSpec {
  SourcePos pos;
  std::string label;         // "format -> device/channel", for the view and messages
  ChannelRef to;
  TextTemplate text;         // `from:` + format is a template of one field
  SourcePos format_pos;      // where `format:` is (check --datarefs names a field's format there)
  Points calibrate;          // `from:` only: its value -> the number shown
  std::optional<std::string> park;
  // `length:` the bytes of each text dataref it shows (%s) read over UDP (NAME[0] ..
  // NAME[length-1]); the Web API brings the whole value.
  int length = kDefaultTextLength;
  SourcePos length_pos;
  static constexpr int kDefaultTextLength = 40;  // acf_ICAO's, acf_tailnum's; nav ids fit in it
  bool shows_text() const;  // some field is %s
};

// `aircraft: { ICAO: { NAME: animation entry } }`: while X-Plane's acf_ICAO is ICAO, these
// entries replace the animations of the same name (every OBJ read and checked at load).
struct AircraftSpec {
  std::string icao;
  SourcePos pos;
  std::vector<AnimationSpec> animations;  // each names an entry of PanelConfig::animations
};

struct PanelConfig {
  std::string file;
  std::string panel;
  // Seconds the outputs have at stop to slew to park (each at its own slew), then the daemon
  // exits; what is still on its way then is written at park at once.
  double stop_within = 2.0;
  std::vector<DeviceSpec> devices;
  std::optional<YAML::Node> xplane;         // `sim: { xplane: {...} }`, read by the link
  std::optional<YAML::Node> share_mqtt;     // `share: { mqtt: {...} }`, read by the share link
  std::optional<WebSpec> web;               // `web:`, the console
  std::vector<InputSpec> inputs;
  std::vector<AnimationSpec> animations;
  std::vector<AircraftSpec> aircraft;        // per-aircraft replacements of animations (optional)
  std::vector<OutputSpec> outputs;
  std::vector<TextOutputSpec> text_outputs;  // the outputs with `format:`
  std::shared_ptr<DatarefTable> datarefs;   // every name the panel mentions, interned

  const DeviceSpec* device(std::string_view name) const;
  const AnimationSpec* animation(std::string_view name) const;
};

// Reads and validates a panel file. All errors of the file are reported in one run (into
// diags, with FILE:LINE:COL); returns nullopt if there was any error. With `partial`, what
// could be read of a file with errors is left there (its devices, for `check` to read their
// settings too and report every error at once).
std::optional<PanelConfig> load_panel(const std::string& path, Diagnostics& diags, PanelConfig* partial = nullptr);
// The same from text (tests, stdin); `file` is the name used in messages and the directory
// that relative `obj:` paths start from.
std::optional<PanelConfig> load_panel_text(const std::string& text, const std::string& file, Diagnostics& diags,
                                           PanelConfig* partial = nullptr);

}  // namespace pb::config
