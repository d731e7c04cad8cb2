#pragma once
// `reconnect: { first_ms: 250, max_ms: 5000 }`: how soon a driver reopens a device that is
// missing, and how far its backoff grows (the delay doubles from first_ms up to max_ms). One
// key, one reader and one default for every family that reconnects by itself. The form of
// earlier versions, `reconnect_ms: [first, longest]` (and the Modbus family's
// backoff_initial_ms / backoff_max_ms), is still read, with a warning naming the new key.
#include <chrono>

#include "config/section_keys.hpp"
#include "config/yaml_reader.hpp"

namespace pb::config {

struct Reconnect {
  std::chrono::milliseconds first{250}, max{5000};
  bool operator==(const Reconnect&) const = default;
};

// The keys' entries for a family's key table: `reconnect` and the old `reconnect_ms`.
const KeySpec& reconnect_key();
const KeySpec& reconnect_ms_key();  // deprecated: read with a warning
// The sub-table of `reconnect:` (first_ms, max_ms).
const KeyTable& reconnect_keys();

// Reads `reconnect:` (or the old `reconnect_ms:`) when present: errors at FILE:LINE:COL,
// naming what is valid; `r` (the family's defaults) is left as it is when the keys are absent
// or invalid.
void read_reconnect(MapReader& device, Reconnect& r);

}  // namespace pb::config
