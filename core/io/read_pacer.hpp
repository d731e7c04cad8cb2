#pragma once
// When to read a device that is read less often than it reports. A 1 kHz HID stream costs one
// loop wake-up per report (24 us each on the build VM: 2.4 % of a core before any work); read
// every `interval` seconds instead, the waiting reports are drained in one wake-up, each still
// delivered as its own batch. An isolated report (a button after a quiet minute) is read at
// once: only a stream waits. Times are seconds on the caller's steady clock. Pure.

namespace pb {

class ReadPacer {
 public:
  explicit ReadPacer(double interval) : interval_(interval > 0 ? interval : 0) {}
  // The device became readable at `now`: when to drain it. `now` itself when the last drain
  // was at least an interval ago (or never happened, or the clock stepped back), else the last
  // drain plus the interval.
  double drain_at(double now) const;
  // A drain happened at `now`.
  void drained(double now) {
    last_ = now;
    ever_ = true;
  }
  double interval() const { return interval_; }

 private:
  double interval_;
  bool ever_ = false;
  double last_ = 0;
};

}  // namespace pb
