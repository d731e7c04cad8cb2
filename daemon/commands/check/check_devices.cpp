#include "daemon/commands/check/check_devices.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <algorithm>
#include <map>
#include <ostream>

#include "daemon/families/families.hpp"
#include "diag/plural.hpp"

namespace pb::daemon {

namespace {

struct Opened final : drivers::DriverEvents {
  std::string name, family;
  SourcePos pos;
  std::unique_ptr<drivers::Driver> driver;
  struct Named {
    std::string channel;
    SourcePos pos;
    drivers::Direction direction;
  };
  std::vector<Named> named;  // channels the panel names, where
  bool reported = false;
  drivers::DeviceState state = drivers::DeviceState::offline;
  std::string reason;
  void on_sample(drivers::ChannelId, double, drivers::Clock::time_point) override {}
  void on_state(drivers::DeviceState s, std::string_view why) override {
    reported = true;
    state = s;
    reason = std::string(why);
  }
};

void add_ref(std::map<std::string, Opened*>& by_name, const config::ChannelRef& ref, bool input) {
  auto it = by_name.find(ref.device);
  if (it == by_name.end()) return;
  Opened& d = *it->second;
  const auto dir = input ? drivers::Direction::input : drivers::Direction::output;
  if (std::any_of(d.named.begin(), d.named.end(), [&](auto& n) { return n.channel == ref.channel && n.direction == dir; }))
    return;
  auto r = input ? d.driver->bind_input(ref.channel) : d.driver->bind_output(ref.channel);
  if (std::holds_alternative<drivers::ChannelId>(r)) d.named.push_back({ref.channel, ref.pos, dir});
}

}  // namespace

bool check_devices(const config::PanelConfig& panel, Diagnostics& diags, std::ostream& out, double wait) {
  boost::asio::io_context loop;
  DriverContext ctx{drivers::Clock::now(), std::make_shared<sim::OutputRecorder>(),
                    std::make_shared<drivers::DriverMemory>()};
  std::vector<std::unique_ptr<Opened>> devices;
  std::map<std::string, Opened*> by_name;
  for (auto& parsed : parse_devices(panel, diags)) {
    auto d = std::make_unique<Opened>();
    d->name = parsed.spec->name;
    d->family = parsed.family->name;
    d->pos = parsed.spec->pos;
    d->driver = create_driver(parsed, ctx, diags);
    if (!d->driver) continue;
    by_name[d->name] = d.get();
    devices.push_back(std::move(d));
  }
  for (const auto& in : panel.inputs) {
    for (const auto& r : in.from) add_ref(by_name, r, true);
    for (const auto* r : {&in.encoder.a, &in.encoder.b, &in.encoder.up, &in.encoder.down})
      if (*r) add_ref(by_name, **r, true);
  }
  for (const auto& o : panel.outputs) add_ref(by_name, o.to, false);

  for (auto& d : devices) d->driver->start(loop, *d);
  // Run until every device is online (or degraded: it said why) or the wait is over.
  boost::asio::steady_timer poll(loop);
  const auto until = drivers::Clock::now() + std::chrono::duration_cast<drivers::Clock::duration>(
                                                   std::chrono::duration<double>(wait));
  std::function<void()> check = [&] {
    const bool settled = std::all_of(devices.begin(), devices.end(), [](auto& d) {
      return d->reported && d->state != drivers::DeviceState::offline;
    });
    if (settled || drivers::Clock::now() >= until) return loop.stop();
    poll.expires_after(std::chrono::milliseconds(20));
    poll.async_wait([&](const boost::system::error_code& ec) {
      if (!ec) check();
    });
  };
  check();
  loop.run();

  bool ok = true;
  for (auto& d : devices) {
    // Drivers name their device in their reasons ("device 'stick': ..."); the line already does.
    if (const std::string own = "device '" + d->name + "': "; d->reason.rfind(own, 0) == 0) d->reason.erase(0, own.size());
    const std::string what = "device " + d->name + " (" + d->family + ")";
    if (d->state == drivers::DeviceState::offline) {
      diags.error(d->pos, what + " is not there: " + (d->reported ? d->reason : "it did not answer") + " (--devices)");
      ok = false;
    } else if (d->state == drivers::DeviceState::degraded) {
      diags.error(d->pos, what + " is there but degraded: " + d->reason + " (--devices)");
      ok = false;
    } else {
      // The device's own list decides (a driver that lists none accepted the names at bind).
      const auto have = d->driver->channels();
      std::size_t missing = 0;
      for (const auto& n : d->named) {
        if (have.empty() || d->driver->offers(n.channel, n.direction)) continue;
        std::vector<std::string> names;
        for (const auto& c : have) names.push_back(c.name);
        diags.error(n.pos, d->name + " has no channel " + n.channel + config::did_you_mean(n.channel, names) + " (--devices)");
        ++missing;
        ok = false;
      }
      if (missing == 0)
        out << "  " << what << ": online, " << count_of(d->named.size(), "channel") << " named, all there\n";
    }
    d->driver->stop();
  }
  loop.restart();
  loop.poll();  // let the drivers' cancelled handlers finish
  return ok;
}

}  // namespace pb::daemon
