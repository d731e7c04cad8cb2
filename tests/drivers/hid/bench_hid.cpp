// How many input reports per second the HID path decodes and delivers: a 64-channel device
// (8 16-bit axes, 4 8-bit dials, 48 buttons, 4 hats; 29-byte reports with the id), every
// channel bound, each report changing every value, decoded and handed to a DriverEvents-like
// sink the way HidDriver does it. Prints a table; no pass/fail (goal: >= 1e6 reports/s).
//   build/bin/bench_hid [seconds]
#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "drivers/hid/channel_table.hpp"
#include "drivers/hid/report_decoder.hpp"
#include "drivers/hid/report_descriptor.hpp"

namespace {

// Built item by item like a home-cockpit board's descriptor (ArduinoJoystickLibrary style).
std::vector<std::uint8_t> descriptor_64() {
  return {0x05, 0x01, 0x09, 0x04, 0xa1, 0x01, 0x85, 0x01,
          // 8 axes, 16 bits: X Y Z Rx Ry Rz + 2 sliders
          0x15, 0x00, 0x27, 0xff, 0xff, 0x00, 0x00, 0x75, 0x10, 0x95, 0x08, 0x09, 0x30, 0x09, 0x31, 0x09, 0x32, 0x09,
          0x33, 0x09, 0x34, 0x09, 0x35, 0x09, 0x36, 0x09, 0x36, 0x81, 0x02,
          // 4 dials, 8 bits
          0x26, 0xff, 0x00, 0x75, 0x08, 0x95, 0x04, 0x09, 0x37, 0x09, 0x37, 0x09, 0x37, 0x09, 0x37, 0x81, 0x02,
          // 48 buttons
          0x05, 0x09, 0x19, 0x01, 0x29, 0x30, 0x15, 0x00, 0x25, 0x01, 0x75, 0x01, 0x95, 0x30, 0x81, 0x02,
          // 4 hats, 4 bits, null state
          0x05, 0x01, 0x09, 0x39, 0x09, 0x39, 0x09, 0x39, 0x09, 0x39, 0x15, 0x00, 0x25, 0x07, 0x35, 0x00, 0x46, 0x3b,
          0x01, 0x75, 0x04, 0x95, 0x04, 0x81, 0x42, 0xc0};
}

// This thread's CPU time: on a shared machine wall time also counts other processes' turns.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

struct Sink {
  double sum = 0;
  std::uint64_t samples = 0;
  void on_sample(std::uint32_t, double v) {
    sum += v;
    ++samples;
  }
};

}  // namespace

int main(int argc, char** argv) {
  using namespace pb::hid;
  double seconds = argc > 1 ? std::atof(argv[1]) : 2.0;
  auto parsed = parse_report_descriptor(descriptor_64());
  if (!parsed.descriptor) {
    std::fprintf(stderr, "bench_hid: %s\n", parsed.error.c_str());
    return 1;
  }
  auto channels = build_channels(*parsed.descriptor);
  std::vector<std::uint32_t> bound;  // the named (not .raw) channels, as a panel would bind them
  for (std::uint32_t c = 0; c < channels.size(); ++c)
    if (channels[c].kind != ChannelKind::raw) bound.push_back(c);
  ReportDecoder dec(*parsed.descriptor, channels);
  dec.set_wanted(bound);  // as HidDriver does: only bound channels are decoded
  std::size_t bytes = parsed.descriptor->report(ReportType::input, 1)->wire_bytes(true);

  // 256 distinct reports so every value changes from one report to the next.
  std::vector<std::vector<std::uint8_t>> reports(256, std::vector<std::uint8_t>(bytes));
  for (std::size_t i = 0; i < reports.size(); ++i) {
    reports[i][0] = 0x01;
    for (std::size_t b = 1; b < bytes; ++b) reports[i][b] = std::uint8_t(i * 31 + b * 7);
  }
  std::vector<double> last(channels.size(), -1e9);
  Sink sink;
  std::uint64_t n = 0;
  double cpu_start = cpu_seconds();
  auto start = std::chrono::steady_clock::now();
  auto end = start + std::chrono::duration<double>(seconds);
  auto now = start;
  while (now < end) {
    for (int k = 0; k < 4096; ++k, ++n) {
      auto r = dec.decode(reports[n & 255]);
      for (std::uint32_t c : r.channels) {
        if (!dec.present(c)) continue;
        double v = dec.value(c);
        if (v == last[c]) continue;  // the driver delivers changes only
        last[c] = v;
        sink.on_sample(c, v);
      }
    }
    now = std::chrono::steady_clock::now();
  }
  double s = std::chrono::duration<double>(now - start).count();
  double cpu = cpu_seconds() - cpu_start;
  std::printf("%-40s %16s %16s %14s %12s\n", "case", "reports/s (wall)", "reports/CPU-s", "samples/CPU-s",
              "CPU ns/rep");
  std::printf("%-40s %16.0f %16.0f %14.0f %12.1f\n", "64 channels, 29-byte report, all bound", n / s, n / cpu,
              sink.samples / cpu, 1e9 * cpu / n);
  std::printf("(%zu channels bound, %llu reports, checksum %.1f)\n", bound.size(), (unsigned long long)n, sink.sum);
  return 0;
}
