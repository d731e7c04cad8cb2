// The channels a gpio device offers, and the messages for channels it does not; with no chip
// on this machine, start() goes offline naming the chip and keeps retrying without a crash.
#include "drivers/gpio/gpio_channels.hpp"

#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>

#include "config/yaml_reader.hpp"
#include "drivers/gpio/gpio_driver.hpp"
#include "support/settings_parse.hpp"

namespace pb::gpio {
namespace {

using drivers::ChannelId;
using drivers::Direction;

GpioSettings settings() {
  return test::accepted("chip: gpio-sim-missing\nreconnect: { first_ms: 10, max_ms: 20 }\n"
      "inputs: { gear: 17, enc.a: 22 }\n"
      "matrix: { keys: { rows: [5, 6, 7], columns: [12, 13] } }\n"
      "outputs: { gear_lamp: 24 }\n", "devices.pi", parse_gpio_settings);
}

std::string text(const drivers::BindResult& r) { return std::holds_alternative<std::string>(r) ? std::get<std::string>(r) : ""; }

TEST(GpioChannels, IdsAreInputsThenKeysThenOutputs) {
  GpioChannels t("pi", settings());
  ASSERT_EQ(t.all().size(), 2u + 6u + 1u);
  EXPECT_EQ(std::get<ChannelId>(t.bind("gear", Direction::input)), t.input(0));
  EXPECT_EQ(std::get<ChannelId>(t.bind("enc.a", Direction::input)), t.input(1));
  EXPECT_EQ(std::get<ChannelId>(t.bind("keys.0.0", Direction::input)), t.key(0, 0, 0));
  EXPECT_EQ(std::get<ChannelId>(t.bind("keys.2.1", Direction::input)), t.key(0, 2, 1));
  EXPECT_EQ(t.all()[t.key(0, 1, 0)].name, "keys.1.0");
  EXPECT_EQ(std::get<ChannelId>(t.bind("gear_lamp", Direction::output)), t.output(0));
}

TEST(GpioChannels, UnknownInputListsTheDeclaredInputs) {
  GpioChannels t("pi", settings());
  EXPECT_EQ(text(t.bind("gaer", Direction::input)),
            "device 'pi' (gpio) has no input channel 'gaer' (did you mean 'gear'?); inputs: gear, enc.a, keys.R.C (R 0..2, C 0..1)");
  EXPECT_EQ(text(t.bind("keys.3.0", Direction::input)).rfind("device 'pi' (gpio) has no input channel 'keys.3.0'", 0), 0u);
}

TEST(GpioChannels, UnknownOutputListsTheDeclaredOutputs) {
  GpioChannels t("pi", settings());
  EXPECT_EQ(text(t.bind("lamp", Direction::output)), "device 'pi' (gpio) has no output channel 'lamp'; outputs: gear_lamp");
}

TEST(GpioChannels, WrongDirectionSaysHowItIsDeclared) {
  GpioChannels t("pi", settings());
  EXPECT_EQ(text(t.bind("gear", Direction::output)),
            "device 'pi' (gpio): channel 'gear' is declared as an input, not an output; outputs: gear_lamp");
  EXPECT_EQ(text(t.bind("gear_lamp", Direction::input)).rfind("device 'pi' (gpio): channel 'gear_lamp' is declared as an output", 0),
            0u);
}

TEST(GpioChannels, DriverListsChannelsWithDirections) {
  GpioDriver d("pi", settings());
  const auto ch = d.channels();
  ASSERT_EQ(ch.size(), 9u);
  EXPECT_EQ(ch[0].name, "gear");
  EXPECT_EQ(ch[0].direction, Direction::input);
  EXPECT_EQ(ch[8].name, "gear_lamp");
  EXPECT_EQ(ch[8].direction, Direction::output);
  EXPECT_NE(ch[2].detail.find("row line 5, column line 12"), std::string::npos) << ch[2].detail;
  EXPECT_TRUE(std::holds_alternative<std::string>(d.bind_input("nope")));
}

struct Recorder : drivers::DriverEvents {
  std::vector<std::string> reasons;
  int samples = 0;
  void on_sample(ChannelId, double, drivers::Clock::time_point) override { ++samples; }
  void on_state(drivers::DeviceState, std::string_view reason) override { reasons.emplace_back(reason); }
};

TEST(GpioChannels, MissingChipIsOfflineNamingItAndRetried) {
  boost::asio::io_context loop;
  Recorder rec;
  GpioDriver d("pi", settings());
  ASSERT_TRUE(std::holds_alternative<ChannelId>(d.bind_input("gear")));
  d.start(loop, rec);
  EXPECT_EQ(d.state(), drivers::DeviceState::offline);
  loop.run_for(std::chrono::milliseconds(120));  // retries at 10, 20, 20, ... ms
  EXPECT_GE(d.counters().errors, 3u);
  EXPECT_EQ(rec.samples, 0);
  d.stop();
  ASSERT_EQ(rec.reasons.size(), 2u);  // the failure once (not once per retry), then the stop
  EXPECT_EQ(rec.reasons[0].rfind("device 'pi': GPIO chip 'gpio-sim-missing' not found", 0), 0u) << rec.reasons[0];
  EXPECT_NE(rec.reasons[0].find("chips present: "), std::string::npos) << rec.reasons[0];
  EXPECT_EQ(rec.reasons[1], "device 'pi': stopped");
}

}  // namespace
}  // namespace pb::gpio
