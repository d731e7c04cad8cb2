// Another panel's daemon, as a process of its own, so that a test can SIGKILL it (the broker
// then publishes its Last Will) and start it again.
//   mqtt_share_peer PORT PANEL DATAREF VALUE|-
// gives DATAREF (publishing VALUE, or nothing with -) and runs until killed; prints "connected"
// once the link is.
#include <boost/asio/io_context.hpp>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "links/mqtt/mqtt_link.hpp"

namespace {

struct Quiet : pb::mqtt::ShareListener {
  void on_value(std::size_t, double) override {}
  void on_stale(std::size_t) override {}
  void on_link_state(bool, std::string_view why) override {
    std::fprintf(stderr, "%.*s\n", int(why.size()), why.data());
  }
  void on_connected() override {
    std::printf("connected\n");
    std::fflush(stdout);
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: mqtt_share_peer PORT PANEL DATAREF VALUE|-\n");
    return 2;
  }
  boost::asio::io_context io;
  pb::mqtt::ShareConfig cfg;
  cfg.broker = {"127.0.0.1", static_cast<std::uint16_t>(std::atoi(argv[1])), false};
  cfg.min_period = 0;
  Quiet listener;
  pb::mqtt::MqttLink link(io, cfg, argv[2], listener);
  link.set_datarefs({std::string(argv[3])}, {});
  if (std::string(argv[4]) != "-") link.publish(0, std::atof(argv[4]));
  if (auto why = link.start()) {
    std::fprintf(stderr, "%s\n", why->c_str());
    return 1;
  }
  io.run();
  return 0;
}
