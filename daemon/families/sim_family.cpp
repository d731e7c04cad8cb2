// driver: sim, the simulated twin of every family (generated or replayed inputs, recorded outputs).
#include "daemon/families/family_entries.hpp"
#include "drivers/sim/sim_driver.hpp"

namespace pb::daemon {

namespace {
// Sim devices of one run share its epoch (t = 0 of generators and faults) and its recorder.
std::unique_ptr<drivers::Driver> make_sim(std::string device, const sim::SimSettings& settings,
                                          const DriverContext& ctx) {
  return std::make_unique<sim::SimDriver>(std::move(device), settings, sim::SimContext{ctx.epoch, ctx.recorder});
}
std::string sim_rule(const sim::SimSettings&) { return "# no device node (simulated)"; }
}  // namespace

DriverFamily sim_family() {
  return typed_family<&sim::parse_sim_settings, &make_sim, &sim_rule>(
      sim::sim_keys(), "simulated device: generated or replayed inputs, recorded outputs, fault injection");
}

}  // namespace pb::daemon
