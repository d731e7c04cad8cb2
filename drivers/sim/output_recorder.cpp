#include <cmath>
#include "drivers/sim/output_recorder.hpp"

#include <cerrno>
#include <cstring>

namespace pb::sim {

std::optional<std::string> OutputRecorder::open(const std::string& path, bool truncate) {
  std::lock_guard lock(mutex_);
  if (file_) std::fclose(file_);
  file_ = std::fopen(path.c_str(), truncate ? "w" : "a");
  if (!file_) return "cannot open record file " + path + ": " + std::strerror(errno);
  return std::nullopt;
}

OutputRecorder::~OutputRecorder() {
  if (file_) std::fclose(file_);
}

namespace {
void write_json_string(std::FILE* f, const std::string& s) {
  std::fputc('"', f);
  for (char c : s) {
    if (c == '"' || c == '\\') std::fputc('\\', f);
    if (static_cast<unsigned char>(c) < 0x20) {
      std::fprintf(f, "\\u%04x", c);
      continue;
    }
    std::fputc(c, f);
  }
  std::fputc('"', f);
}
}  // namespace

void OutputRecorder::record(double t, const std::string& device, const std::string& channel, double value) {
  std::lock_guard lock(mutex_);
  if (observer_) observer_(t, device, channel, value);
  if (keep_) records_.push_back({t, device, channel, value, false});
  if (!file_) return;
  write_head(t, device, channel);
  std::fprintf(file_, ",\"value\":%.15g}\n", value);
}

void OutputRecorder::record_release(double t, const std::string& device, const std::string& channel) {
  std::lock_guard lock(mutex_);
  if (keep_) records_.push_back({t, device, channel, std::nan(""), true});
  if (!file_) return;
  write_head(t, device, channel);
  std::fputs(",\"released\":true}\n", file_);
}

void OutputRecorder::write_head(double t, const std::string& device, const std::string& channel) {
  std::fprintf(file_, "{\"t\":%.6f,\"device\":", t);
  write_json_string(file_, device);
  std::fputs(",\"channel\":", file_);
  write_json_string(file_, channel);
}

void OutputRecorder::flush() {
  std::lock_guard lock(mutex_);
  if (file_) std::fflush(file_);
}

std::vector<Record> OutputRecorder::records() const {
  std::lock_guard lock(mutex_);
  return records_;
}

}  // namespace pb::sim
