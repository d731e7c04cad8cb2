#pragma once
// The thread that owns one bus. libmodbus blocks for a whole exchange (up to the response
// timeout), so each bus gets its own thread and the loop thread never waits on a device.
//
// Lifecycle: construct (no I/O) -> start() (thread connects, then polls and writes) ->
// write() from any thread, any number of times -> stop() (flushes pending writes once,
// closes, joins). The callbacks run on the worker thread; the driver turns them into posts to
// its io_context, so they must be cheap and must not call back into the worker.
//
// Schedule: pending writes go first (an output waits for at most one read); then the read
// request with the earliest due time among units that may be asked (an offline unit waits for
// its backoff). A request keeps its cadence through small delays; one more than a period
// behind is rescheduled from now instead of catching up in a burst, so a slow or dead unit
// costs the others at most one response timeout (times 1 + retries while it was online) per
// turn.
//
// Refused reads: a read the unit answers with an exception (an address it does not have, in
// the span or in a merged gap) is split in two halves by channel (split_read), both due at
// once, until the refused addresses stand alone: each refused channel is reported once (unit,
// table, address, channel name) and asked again with backoff (backoff_initial .. backoff_max),
// while every other channel keeps its poll rate. A channel never read stays unknown (no sample,
// no stale): the daemon parks what reads it.
// Faults that leave the device's state as it is (a unit timing out while another is offline,
// a refused write) are reported through `fault`, the first of each kind at once, then at most
// one per minute per kind (drivers/common/fault_limiter.hpp).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "drivers/common/driver.hpp"
#include "drivers/common/fault_limiter.hpp"
#include "io/backoff.hpp"
#include "drivers/modbus/modbus_link.hpp"
#include "drivers/modbus/read_planner.hpp"
#include "drivers/modbus/unit_health.hpp"
#include "drivers/modbus/write_queue.hpp"

namespace pb::modbus {

// Samples of exchanges that come faster than this may be delivered together (see
// modbus_driver.cpp); slower ones, and everything before the worker sleeps, go out at once.
inline constexpr auto kBatchWindow = std::chrono::microseconds(250);

struct Sample {
  std::size_t channel;  // index into ModbusSettings::channels
  double value;
};

struct WorkerCallbacks {
  std::function<void(std::vector<Sample>, std::chrono::steady_clock::time_point)> samples;
  std::function<void(std::vector<std::size_t>)> stale;
  std::function<void(drivers::DeviceState, std::string)> state;  // on a change of state
  std::function<void(std::string)> reason;                        // a new cause, same state
  std::function<void(std::string)> fault;                         // news that changes no state
  // Called between exchanges: deliver what is held back (`force`: the worker is about to
  // sleep, deliver everything now).
  std::function<void(bool force)> flush;
};

struct WorkerCounters {
  std::atomic<std::uint64_t> samples_in{0};
  std::atomic<std::uint64_t> writes_out{0};   // write requests confirmed by a unit
  std::atomic<std::uint64_t> errors{0};       // failed exchanges and failed connects
  std::atomic<std::uint64_t> reconnects{0};
  std::atomic<std::uint64_t> dropped{0};
  std::atomic<std::uint64_t> reads{0};        // read requests answered
};

struct UnitStatus {
  int id = 0;
  drivers::DeviceState state = drivers::DeviceState::offline;
  int consecutive_failures = 0;
  std::uint64_t failures = 0;
  std::uint64_t exceptions = 0;
};

class BusWorker {
 public:
  using Clock = std::chrono::steady_clock;

  // `inputs`/`outputs`: channel indices bound by the panel. Output slot i is outputs[i].
  BusWorker(const ModbusSettings& settings, std::vector<std::size_t> inputs, std::vector<std::size_t> outputs,
            WorkerCallbacks callbacks, WorkerCounters& counters);
  ~BusWorker();
  BusWorker(const BusWorker&) = delete;
  BusWorker& operator=(const BusWorker&) = delete;

  void start();
  void write(std::size_t output_slot, const RawValue& value);
  // One change set: every value is queued under one lock, so the worker sees them together
  // and merges them into as few requests as it can.
  void write_set(const std::vector<std::pair<std::size_t, RawValue>>& values);
  void stop();

  std::vector<UnitStatus> units() const;
  std::size_t planned_reads() const;
  // Channels (indices into the settings' list) whose read the unit refuses, alone in their
  // request and asked again with backoff.
  std::vector<std::size_t> refused_channels() const;

 private:
  struct Request {
    PlannedRead read;
    Clock::duration period;
    Clock::time_point next_due;
    Backoff backoff;       // while refused: the delay before asking again
    bool refused = false;  // a single channel the unit refuses (reported once)
  };
  struct Unit {
    UnitHealth health;
    UnitStatus status;
  };

  void run();
  bool ensure_connected(std::unique_lock<std::mutex>& lk);
  bool do_writes(std::unique_lock<std::mutex>& lk, Clock::time_point now, bool final_flush);
  bool do_read(std::unique_lock<std::mutex>& lk, Clock::time_point now);
  Clock::time_point next_wake() const;
  void lost_connection(const std::string& reason);
  // `quiet`: the caller reports the fault itself (a refused read, see refused()).
  void record(int unit, std::uint32_t request, const LinkResult& r, Clock::time_point now, bool quiet = false);
  // Request i was refused: split it, or (a single channel) report it once and back off.
  void refused(std::size_t i, const LinkResult& r, Clock::time_point now);
  void mark_stale(const PlannedRead& read);
  // Reports the device state if it changed (true); `reason` empty: no new cause, describe the
  // units.
  bool publish_state(std::string reason);
  void fault(const std::string& kind, const std::string& text, Clock::time_point now);
  std::string summary() const;
  Unit& unit(int id) { return units_.at(id); }

  const ModbusSettings& settings_;
  std::vector<std::size_t> outputs_;
  WorkerCallbacks callbacks_;
  WorkerCounters& counters_;
  ModbusLink link_;                 // worker thread only
  std::vector<std::uint16_t> words_;  // worker thread only: the last read's registers

  mutable std::mutex mutex_;        // guards everything below
  std::condition_variable wake_;
  bool stopping_ = false;
  WriteQueue queue_;
  std::vector<Request> reads_;
  std::map<int, Unit> units_;
  std::vector<std::optional<double>> last_;  // per channel: the last value delivered, none = stale
  Backoff bus_backoff_;
  Clock::time_point reconnect_at_ = Clock::time_point::min();
  bool ever_connected_ = false;
  Clock::duration last_exchange_{};  // how long the last read took: predicts the next one
  std::optional<drivers::DeviceState> published_;
  drivers::FaultLimiter faults_;

  std::thread thread_;              // last: started after everything it uses exists
};

}  // namespace pb::modbus
