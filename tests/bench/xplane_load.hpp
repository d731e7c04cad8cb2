#pragma once
// The load both X-Plane benches (bench_xplane, bench_xplane_panel) put on the link, read from
// their command lines: --datarefs N --rate HZ --seconds S --fifo 0|1.
#include <cstdlib>
#include <cstring>

namespace pb::bench {

struct XPlaneLoad {
  int datarefs = 2000;
  double rate = 60;      // the fake sim's frame rate, Hz
  double seconds = 10;   // measured
  bool fifo = false;     // the loop thread at SCHED_FIFO
};

// Reads one `key value` pair into `load`; false for a key that is not one of the load's.
inline bool read_load_option(XPlaneLoad& load, const char* key, const char* value) {
  if (!std::strcmp(key, "--datarefs")) load.datarefs = std::atoi(value);
  else if (!std::strcmp(key, "--rate")) load.rate = std::atof(value);
  else if (!std::strcmp(key, "--seconds")) load.seconds = std::atof(value);
  else if (!std::strcmp(key, "--fifo")) load.fifo = std::atoi(value) != 0;
  else return false;
  return true;
}

}  // namespace pb::bench
