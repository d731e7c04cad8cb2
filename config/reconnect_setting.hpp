#pragma once
// `reconnect_ms: [first, longest]`: how soon a driver reopens a device that is missing, and
// how far its backoff grows. One reader for every driver family that reconnects by itself.
#include <chrono>

#include "config/yaml_reader.hpp"

namespace pb::config {

// Reads the key when present (errors at its FILE:LINE:COL, naming what is valid); leaves
// `first` and `longest` (the family's defaults) as they are when it is absent or invalid.
void read_reconnect_ms(MapReader& device, std::chrono::milliseconds& first, std::chrono::milliseconds& longest);

}  // namespace pb::config
