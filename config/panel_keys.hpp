#pragma once
// The key tables of the panel file's own sections (the devices' settings belong to their
// driver families, the X-Plane link's to drivers/xplane). Read by the section readers,
// written out by `panelbridge schema`.
#include <string_view>
#include <utility>
#include <vector>

#include "config/section_keys.hpp"

namespace pb::config {

const KeyTable& panel_keys();  // the top level: panel, stop_within, devices, sim, inputs, animations, outputs, share, web
const KeyTable& sim_keys();    // sim: { xplane: ... }
const KeyTable& share_keys();  // share: { mqtt: ... }

// inputs[]: one table per kind (the kind follows from the keys: encoder:, positions:,
// command:, or mode:).
const KeyTable& axis_input_keys();
const KeyTable& switch_input_keys();      // mode: momentary | toggle
const KeyTable& hysteresis_input_keys();  // mode: hysteresis
const KeyTable& multi_input_keys();       // positions:
const KeyTable& encoder_input_keys();     // encoder:
const KeyTable& encoder_keys();           // the encoder: { ... } mapping
const KeyTable& command_input_keys();     // command:

// animations.NAME: an OBJ8 snippet or a block of an .obj file.
const KeyTable& anim_animation_keys();
const KeyTable& obj_animation_keys();
const KeyTable& block_keys();             // block: { ... }

const KeyTable& output_keys();            // outputs[]
const KeyTable& text_output_keys();       // outputs[] with format:
const KeyTable& web_keys();               // web: { ... } (web_reader.cpp)

// Every table above (the schema writes each as a definition).
std::vector<const KeyTable*> panel_tables();

// JSON Schema definitions the custom keys of any table may $ref ("#/definitions/ID"):
// boolean, channel, dataref, points, reconnect_ms, hex_id, gpio_line, duration, input, animation.
const std::vector<std::pair<std::string_view, std::string_view>>& shared_schema_definitions();

}  // namespace pb::config
