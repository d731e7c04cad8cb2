// The key tables of the panel file's sections (see key_table.hpp). The readers
// (panel_loader.cpp, inputs_reader.cpp, animations_reader.cpp, outputs_reader.cpp) read
// through these; `panelbridge schema` writes them out.
#include "config/panel_keys.hpp"

#include "config/panel_config.hpp"

namespace pb::config {

namespace {
constexpr std::string_view kChannel = R"j({"$ref": "#/definitions/channel"})j";
constexpr std::string_view kDataref = R"j({"$ref": "#/definitions/dataref"})j";

const KeySpec kFrom{.name = "from", .type = KeyType::custom, .doc = "DEVICE/CHANNEL, e.g. quadrant/axis.Z",
                    .required = true, .schema = kChannel};
const KeySpec kTo{.name = "to", .type = KeyType::custom,
                  .doc = "the dataref it writes, name or name[i], e.g. sim/cockpit2/engine/actuators/throttle_ratio[0]",
                  .required = true, .schema = kDataref};
}  // namespace

const KeyTable& sim_keys() {
  static const KeyTable t{
      .id = "sim",
      .doc = "the link to the simulator",
      .keys = {{.name = "xplane", .type = KeyType::table, .doc = "the X-Plane UDP link (RREF, DREF, CMND, BECN)",
                .sub_id = "xplane"}}};
  return t;
}

const KeyTable& share_keys() {
  static const KeyTable t{
      .id = "share",
      .doc = "local datarefs shared with the cockpit's other panels",
      .keys = {{.name = "mqtt", .type = KeyType::table,
                .doc = "through an MQTT broker (Mosquitto): what this panel gives and takes",
                .sub_id = "share_mqtt"}}};
  return t;
}

const KeyTable& panel_keys() {
  static const KeyTable t{
      .id = "panel_file",
      .doc = "One panel: its devices, inputs (channels -> datarefs), animations (OBJ8 blocks) and outputs (blocks "
             "-> channels). `panelbridge check FILE` validates everything this schema cannot (channels, OBJ8 text, "
             "one writer per dataref).",
      .keys = {
          {.name = "panel", .type = KeyType::custom,
           .doc = "the panel's name (the systemd instance): letters, digits, - and _", .required = true,
           .schema = R"j({"type": "string", "pattern": "^[A-Za-z0-9_-]{1,64}$"})j"},
          {.name = "stop_within", .type = KeyType::number,
           .doc = "seconds the outputs have at stop to slew to park before the daemon exits", .min = 0,
           .max = kMaxStopWithin, .default_text = "2"},
          {.name = "devices", .type = KeyType::custom, .doc = "NAME: { driver: ..., its settings }",
           .required = true,
           .schema = R"j({"type": "object", "propertyNames": {"pattern": "^[^/]+$"},
                         "additionalProperties": {"$ref": "#/definitions/device"}})j"},
          {.name = "sim", .type = KeyType::table, .doc = "the link to the simulator (optional)", .sub = &sim_keys()},
          {.name = "inputs", .type = KeyType::custom,
           .doc = "device channels -> datarefs; the keys of an entry say its kind",
           .schema = R"j({"type": "array", "items": {"$ref": "#/definitions/input"}})j"},
          {.name = "animations", .type = KeyType::custom,
           .doc = "NAME: { anim: SNIPPET } or NAME: { obj: FILE, block: {...} }",
           .schema = R"j({"type": "object", "propertyNames": {"pattern": "^[^./ ]+$"},
                         "additionalProperties": {"$ref": "#/definitions/animation"}})j"},
          {.name = "aircraft", .type = KeyType::custom,
           .doc = "ICAO: { NAME: animation entry }: while X-Plane's acf_ICAO is ICAO, these entries replace the "
                  "animations of the same name (optional)",
           .schema = R"j({"type": "object", "propertyNames": {"pattern": "^[^ \\t]{1,39}$"},
                         "additionalProperties": {"type": "object", "minProperties": 1,
                           "propertyNames": {"pattern": "^[^./ ]+$"},
                           "additionalProperties": {"$ref": "#/definitions/animation"}}})j"},
          {.name = "outputs", .type = KeyType::custom,
           .doc = "block values or datarefs -> device channels; with format: datarefs as text on a display",
           .schema = R"j({"type": "array", "items": {"anyOf": [{"$ref": "#/definitions/output"},
                                                             {"$ref": "#/definitions/text_output"}]}})j"},
          {.name = "share", .type = KeyType::table,
           .doc = "local datarefs shared with the other panels of the cockpit (optional)", .sub = &share_keys()},
          {.name = "web", .type = KeyType::table, .doc = "the web console (optional)", .sub = &web_keys()},
      }};
  return t;
}

const KeyTable& axis_input_keys() {
  static const KeyTable t{
      .id = "axis_input",
      .doc = "an axis: a calibrated continuous value (the default kind)",
      .keys = {
          kFrom,
          kTo,
          {.name = "mode", .type = KeyType::choice, .doc = "axis (the default)", .options = {"axis"},
           .default_text = "axis"},
          {.name = "calibrate", .type = KeyType::points,
           .doc = "[[raw, value], ...], raw increasing, clamped at the ends; absent: raw passes through",
           .min_points = 2},
          {.name = "invert", .type = KeyType::boolean, .doc = "reverse the direction", .default_text = "false"},
          {.name = "centre", .type = KeyType::number, .doc = "the centre of a centred axis (a yoke); deadzone sits there"},
          {.name = "deadzone", .type = KeyType::number,
           .doc = "half-width around centre; without a centre: dead travel at both ends (calibrated units)", .min = 0,
           .default_text = "0"},
          {.name = "deadzone_ends", .type = KeyType::number, .doc = "dead travel at each end (calibrated units)",
           .min = 0, .default_text = "0"},
          {.name = "curve", .type = KeyType::custom,
           .doc = "response exponent 0.05..20 (1 linear), or a table [[in, out], ...]", .default_text = "1",
           .schema = R"j({"anyOf": [{"type": "number", "minimum": 0.05, "maximum": 20},
                                   {"allOf": [{"$ref": "#/definitions/points"}], "minItems": 2}]})j"},
          {.name = "smooth", .type = KeyType::number, .doc = "first-order filter time constant, seconds", .min = 0,
           .max = 60, .default_text = "0"},
          {.name = "min_change", .type = KeyType::number, .doc = "smaller changes are not published", .min = 0,
           .default_text = "0"},
      }};
  return t;
}

const KeyTable& switch_input_keys() {
  static const KeyTable t{
      .id = "switch_input",
      .doc = "a switch: momentary (on while held) or toggle (each press flips)",
      .keys = {
          kFrom,
          kTo,
          {.name = "mode", .type = KeyType::choice, .doc = "momentary: on while held; toggle: each press flips",
           .options = {"momentary", "toggle"}, .required = true},
          {.name = "on", .type = KeyType::number, .doc = "the value when on", .default_text = "1"},
          {.name = "off", .type = KeyType::number, .doc = "the value when off", .default_text = "0"},
      }};
  return t;
}

const KeyTable& hysteresis_input_keys() {
  static const KeyTable t{
      .id = "hysteresis_input",
      .doc = "an analog channel used as a switch, without chatter at the threshold",
      .keys = {
          kFrom,
          kTo,
          {.name = "mode", .type = KeyType::choice, .doc = "hysteresis", .options = {"hysteresis"}, .required = true},
          {.name = "hysteresis", .type = KeyType::custom,
           .doc = "[off_below, on_above], off_below < on_above (raw units)", .required = true,
           .schema = R"j({"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2})j"},
          {.name = "on", .type = KeyType::number, .doc = "the value when on", .default_text = "1"},
          {.name = "off", .type = KeyType::number, .doc = "the value when off", .default_text = "0"},
      }};
  return t;
}

const KeyTable& multi_input_keys() {
  static const KeyTable t{
      .id = "multi_input",
      .doc = "a multi-position switch (a rotary selector): one channel per position",
      .keys = {
          {.name = "positions", .type = KeyType::custom, .doc = "[DEVICE/CHANNEL, ...], one channel per position",
           .required = true,
           .schema = R"j({"type": "array", "items": {"$ref": "#/definitions/channel"}, "minItems": 2})j"},
          {.name = "values", .type = KeyType::custom, .doc = "one value per position", .default_text = "0, 1, 2, ...",
           .schema = R"j({"type": "array", "items": {"type": "number"}})j"},
          {.name = "none", .type = KeyType::number, .doc = "the value when no position is active (between detents)",
           .default_text = "0"},
          kTo,
      }};
  return t;
}

const KeyTable& encoder_keys() {
  static const KeyTable t{
      .id = "encoder",
      .doc = "quadrature lines a: and b:, or buttons up: and down:",
      .keys = {
          {.name = "a", .type = KeyType::custom, .doc = "quadrature line A (DEVICE/CHANNEL)", .schema = kChannel},
          {.name = "b", .type = KeyType::custom, .doc = "quadrature line B", .schema = kChannel},
          {.name = "up", .type = KeyType::custom, .doc = "the button that counts up", .schema = kChannel},
          {.name = "down", .type = KeyType::custom, .doc = "the button that counts down", .schema = kChannel},
          {.name = "transitions", .type = KeyType::integer, .doc = "quadrature transitions per detent: 1, 2 or 4",
           .min = 1, .max = 4, .default_text = "4", .schema = R"j({"enum": [1, 2, 4]})j"},
          {.name = "step", .type = KeyType::number, .doc = "change per detent", .default_text = "1"},
          {.name = "accel", .type = KeyType::points, .doc = "[[detents_per_second, multiplier], ...]"},
          {.name = "min", .type = KeyType::number, .doc = "the lowest value"},
          {.name = "max", .type = KeyType::number, .doc = "the highest value"},
          {.name = "wrap", .type = KeyType::boolean, .doc = "past max comes min (needs min and max)",
           .default_text = "false"},
      },
      .extra_schema = R"j({"oneOf": [{"required": ["a", "b"], "not": {"anyOf": [{"required": ["up"]}, {"required": ["down"]}]}},
                                    {"required": ["up", "down"], "not": {"anyOf": [{"required": ["a"]}, {"required": ["b"]}]}}]})j"};
  return t;
}

const KeyTable& encoder_input_keys() {
  static const KeyTable t{
      .id = "encoder_input",
      .doc = "a rotary encoder counting a dataref up and down",
      .keys = {
          {.name = "encoder", .type = KeyType::table, .doc = "its lines or buttons and how it counts", .required = true,
           .sub = &encoder_keys()},
          kTo,
      }};
  return t;
}

const KeyTable& command_input_keys() {
  static const KeyTable t{
      .id = "command_input",
      .doc = "a button that sends an X-Plane command on press (or holds it while pressed)",
      .keys = {
          kFrom,
          {.name = "command", .type = KeyType::custom, .doc = "the X-Plane command, e.g. sim/lights/landing_lights_toggle",
           .required = true, .schema = R"j({"type": "string", "pattern": "^[^ ]+$"})j"},
          {.name = "hold", .type = KeyType::boolean,
           .doc = "true: the command is held while the button is (a starter, a trim switch); needs sim.xplane.web. "
                  "false: it fires once per press (UDP CMND)",
           .default_text = "false"},
      }};
  return t;
}

const KeyTable& block_keys() {
  static const KeyTable t{
      .id = "block",
      .doc = "which ANIM_begin block: exactly one of name, line, tris, dataref",
      .keys = {
          {.name = "name", .type = KeyType::string,
           .doc = "the Blender object's name XPlane2Blender writes before the block (# 1 Empty: Airspeed Empty), or of "
                  "an object the block draws"},
          {.name = "line", .type = KeyType::integer,
           .doc = "the line of its ANIM_begin (or any line inside it): of the .obj file; for anim: of this panel file",
           .min = 1},
          {.name = "tris", .type = KeyType::integer, .doc = "a TRIS offset it draws", .min = 0},
          {.name = "dataref", .type = KeyType::string, .doc = "a dataref its own commands read"},
      },
      .extra_schema = R"j({"oneOf": [{"required": ["name"]}, {"required": ["line"]}, {"required": ["tris"]},
                                    {"required": ["dataref"]}]})j"};
  return t;
}

const KeyTable& anim_animation_keys() {
  static const KeyTable t{
      .id = "anim_animation",
      .doc = "an OBJ8 snippet in the panel file",
      .keys = {
          {.name = "anim", .type = KeyType::string, .doc = "OBJ8 text: ANIM_begin ... ANIM_end", .required = true},
          {.name = "block", .type = KeyType::table, .doc = "which block, when the snippet has several",
           .sub = &block_keys()},
      }};
  return t;
}

const KeyTable& obj_animation_keys() {
  static const KeyTable t{
      .id = "obj_animation",
      .doc = "a block of an .obj file (the aircraft's own cockpit object)",
      .keys = {
          {.name = "obj", .type = KeyType::string, .doc = "the .obj file, relative to the panel file", .required = true},
          {.name = "block", .type = KeyType::table, .doc = "which block, when the file has several",
           .sub = &block_keys()},
      }};
  return t;
}

const KeyTable& output_keys() {
  static const KeyTable t{
      .id = "output",
      .doc = "a block's rotation, translation or visibility (or a dataref) -> a device channel",
      .keys = {
          {.name = "from", .type = KeyType::custom,
           .doc = "NAME.rotation, NAME.rotation about [x, y, z], NAME.translation, NAME.translation.x|y|z, "
                  "NAME.translation about [x, y, z], NAME.visible, or a dataref",
           .required = true,
           .schema = R"j({"type": "string", "anyOf": [
               {"pattern": "^[^./ ]+\\.(rotation|visible|translation|translation\\.[xyz]|(rotation|translation) about \\[[^\\]]*\\])$"},
               {"pattern": "^[^\\s\\[\\]]*/[^\\s\\[\\]]*(\\[[0-9]+\\])?$"}]})j"},
          {.name = "to", .type = KeyType::custom, .doc = "DEVICE/CHANNEL", .required = true, .schema = kChannel},
          {.name = "calibrate", .type = KeyType::points,
           .doc = "[[from units, device units], ...], first numbers increasing; absent: identity", .min_points = 2},
          {.name = "limits", .type = KeyType::custom, .doc = "[low, high] in device units, never crossed",
           .schema = R"j({"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2})j"},
          {.name = "slew", .type = KeyType::number, .doc = "from units per second (0: no limit)", .min = 0,
           .default_text = "0"},
          {.name = "deadband", .type = KeyType::number, .doc = "from units; smaller changes are not written", .min = 0,
           .default_text = "0"},
          {.name = "park", .type = KeyType::number,
           .doc = "from units: where it rests while its inputs are stale, on stop, on fault; absent: holds"},
          {.name = "on_stale", .type = KeyType::choice, .doc = "what it does while its inputs are stale",
           .options = {"park", "hold"}, .default_text = "park"},
          {.name = "off_when_parked", .type = KeyType::boolean,
           .doc = "once parked the device stops driving the channel (servo pulse off, stepper coils off)",
           .default_text = "false"},
          {.name = "off_delay", .type = KeyType::number,
           .doc = "seconds a parked output is still driven before off_when_parked releases it", .min = 0, .max = 10,
           .default_text = "0.5"},
          {.name = "threshold", .type = KeyType::number,
           .doc = "a lamp from a level: 1 at or above it (below with lit_when: below), else 0"},
          {.name = "lit_when", .type = KeyType::choice, .doc = "which side of the threshold lights the lamp",
           .options = {"above", "below"}, .default_text = "above"},
          {.name = "hysteresis", .type = KeyType::number,
           .doc = "a lit lamp stays lit until the value is this far back past the threshold", .min = 0,
           .default_text = "0"},
      }};
  return t;
}

const KeyTable& text_output_keys() {
  static const KeyTable t{
      .id = "text_output",
      .doc = "datarefs as text on a display channel (a 7-segment module, an LCD line)",
      .keys = {
          {.name = "from", .type = KeyType::custom, .doc = "one dataref, shown through the printf format",
           .schema = R"j({"type": "string", "pattern": "^[^\\s\\[\\]]*/[^\\s\\[\\]]*(\\[[0-9]+\\])?$"})j"},
          {.name = "to", .type = KeyType::custom, .doc = "DEVICE/CHANNEL", .required = true, .schema = kChannel},
          {.name = "format", .type = KeyType::custom,
           .doc = "with from: a printf format (\"%07.3f\"); without: a template of {DATAREF:FORMAT} fields, or a "
                  "list of template lines",
           .required = true,
           .schema = R"j({"anyOf": [{"type": "string"}, {"type": "array", "items": {"type": "string"}, "minItems": 1}]})j"},
          {.name = "calibrate", .type = KeyType::points,
           .doc = "with from: [[dataref value, number shown], ...], first numbers increasing", .min_points = 2},
          {.name = "park", .type = KeyType::string,
           .doc = "the text shown while a value is unknown or stale and at stop (\"\" blanks); absent: dashes"},
          {.name = "length", .type = KeyType::integer,
           .doc = "a text dataref (%s): how many of its bytes are read over UDP, one element each (DataRefs.txt's "
                  "byte[N]); the Web API brings them all",
           .min = 1, .max = 1024, .default_text = "40"},
      }};
  return t;
}

std::vector<const KeyTable*> panel_tables() {
  return {&panel_keys(),          &sim_keys(),          &share_keys(),          &axis_input_keys(),   &switch_input_keys(),
          &hysteresis_input_keys(), &multi_input_keys(), &encoder_input_keys(), &encoder_keys(),
          &command_input_keys(),  &anim_animation_keys(), &obj_animation_keys(), &block_keys(),
          &output_keys(),         &text_output_keys(),  &web_keys()};
}

const std::vector<std::pair<std::string_view, std::string_view>>& shared_schema_definitions() {
  static const std::vector<std::pair<std::string_view, std::string_view>> defs = {
      {"boolean", R"j({"description": "true or false (also yes/no, on/off)",
                      "anyOf": [{"type": "boolean"}, {"enum": ["yes", "no", "on", "off", "true", "false"]}]})j"},
      {"channel", R"j({"type": "string", "pattern": "^[^/]+/.+$",
                      "description": "DEVICE/CHANNEL, a device of devices: and one of its channels, e.g. quadrant/axis.Z"})j"},
      {"dataref", R"j({"type": "string", "pattern": "^[^\\s\\[\\]]+(\\[[0-9]+\\])?$",
                      "description": "an X-Plane dataref, name or name[i], e.g. sim/cockpit2/engine/actuators/throttle_ratio[0]"})j"},
      {"points", R"j({"type": "array", "description": "a table of [x, y] points",
                     "items": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2}})j"},
      {"reconnect_ms", R"j({"type": "array", "items": {"type": "integer", "minimum": 10, "maximum": 600000},
                           "minItems": 2, "maxItems": 2,
                           "description": "[first, longest] reopen delay in ms while the device is missing"})j"},
      {"hex_id", R"j({"description": "an id in hex as lsusb, i2cdetect and candump print it: 0x2341, or \"2341\" in quotes (`check` refuses a bare decimal 2341: YAML reads it as 0x0925)",
                     "anyOf": [{"type": "integer", "minimum": 0}, {"type": "string", "pattern": "^(0[xX])?[0-9A-Fa-f]{1,8}$"}]})j"},
      {"gpio_line", R"j({"description": "a line offset (17) or the chip's line name (GPIO17)",
                        "oneOf": [{"type": "integer", "minimum": 0, "maximum": 65535}, {"type": "string", "minLength": 1}]})j"},
      {"duration", R"j({"description": "a duration with its unit: 250us, 5ms, 0.02s; or 0",
                       "oneOf": [{"type": "string", "pattern": "^[0-9.]+(us|ms|s)$"}, {"const": 0}]})j"},
      {"input", R"j({"anyOf": [{"$ref": "#/definitions/axis_input"}, {"$ref": "#/definitions/switch_input"},
                              {"$ref": "#/definitions/hysteresis_input"}, {"$ref": "#/definitions/multi_input"},
                              {"$ref": "#/definitions/encoder_input"}, {"$ref": "#/definitions/command_input"}]})j"},
      {"animation", R"j({"oneOf": [{"$ref": "#/definitions/anim_animation"}, {"$ref": "#/definitions/obj_animation"}]})j"},
  };
  return defs;
}

}  // namespace pb::config
