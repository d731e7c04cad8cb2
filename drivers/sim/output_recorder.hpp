#pragma once
// Records output writes of sim devices: in memory (tests read it) and, when a path is given,
// to a file of JSON lines {"t":SECONDS,"device":"gauges","channel":"servo.0","value":1500.0};
// a release (Driver::release) is {"t":...,"device":...,"channel":...,"released":true}.
// One recorder serves every sim device of a run and outlives reloads, so a run's file is one
// continuous record.
#include <cstdio>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace pb::sim {

struct Record {
  double t = 0;
  std::string device, channel;
  double value = 0;      // NaN for a release
  bool released = false;  // the device was told to stop driving the channel (off_when_parked)
};

class OutputRecorder {
 public:
  OutputRecorder() = default;
  // Appends to `path` (created if absent); nullopt on success, else the reason.
  std::optional<std::string> open(const std::string& path, bool truncate);
  ~OutputRecorder();
  OutputRecorder(const OutputRecorder&) = delete;
  OutputRecorder& operator=(const OutputRecorder&) = delete;

  void record(double t, const std::string& device, const std::string& channel, double value);
  void record_release(double t, const std::string& device, const std::string& channel);
  void flush();
  std::vector<Record> records() const;
  void keep_in_memory(bool keep) { keep_ = keep; }
  // Called on every record (benchmarks measure write times with it); not thread-safe to set
  // while recording.
  using Observer = std::function<void(double t, const std::string& device, const std::string& channel, double value)>;
  void set_observer(Observer o) { observer_ = std::move(o); }

 private:
  void write_head(double t, const std::string& device, const std::string& channel);
  mutable std::mutex mutex_;
  std::FILE* file_ = nullptr;
  bool keep_ = true;
  std::vector<Record> records_;
  Observer observer_;
};

}  // namespace pb::sim
