// driver: sim, the simulated twin of every family (generated or replayed inputs, recorded outputs).
#include "daemon/families/family_entries.hpp"
#include "drivers/sim/sim_driver.hpp"

namespace pb::daemon {

const DriverFamily& sim_family() {
  static const DriverFamily f{
      .name = "sim",
      .summary = "simulated device: generated or replayed inputs, recorded outputs, fault injection",
      .keys = &sim::sim_keys(),
      .parse = [](config::MapReader& r) -> std::optional<std::any> {
        if (auto s = sim::parse_sim_settings(r)) return std::any(std::move(*s));
        return std::nullopt;
      },
      .create = [](const std::string& device, const std::any& settings, const DriverContext& ctx)
          -> std::unique_ptr<drivers::Driver> {
        return std::make_unique<sim::SimDriver>(device, std::any_cast<const sim::SimSettings&>(settings),
                                                sim::SimContext{ctx.epoch, ctx.recorder});
      },
      .udev_rules = [](const std::any&) { return std::string("# no device node (simulated)"); },
  };
  return f;
}

}  // namespace pb::daemon
