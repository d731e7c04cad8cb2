#pragma once
// The façade of a driver whose state lives in an Impl shared with the loop handlers it posts
// (they hold it, so a handler that runs after the driver is gone finds it alive and sees it is
// stopped). Every family but sim and modbus is built so; this is the contract's list of calls
// written once for them: each call goes to the Impl's function of the same name.
//
// An Impl offers what the contract requires (bind_input, bind_output, start, write, stop,
// state, counters, channels) and whichever of the optional calls its family has (flush,
// release, set_zero, bind_text_output, write_text, hand_over, offers, traits); a call it does
// not offer is the contract's default (driver.hpp).
//
// Every family's Impl keeps the run it joined as `loop` (io_context*), `events`
// (DriverEvents*), `life` (DeviceLifecycle) and `stopped`, and the façade uses them for what
// every family does alike:
//   start(loop, events)  keeps the loop and the events, starts the lifecycle, then calls the
//                        Impl's start() (its timers, the first open); an Impl that joins
//                        otherwise offers start(loop, events) itself (hid, stepper);
//   destruction          (stopped or not) says nothing more to the events (they may be gone
//                        already) and stops a device that was started and not stopped; an Impl
//                        that takes more offers abandon() (a stepper halts without remembering).
//
// The Impl is complete only in its driver's .cpp, so the calls are defined in
// pimpl_driver_calls.hpp, which that .cpp includes before it instantiates the façade
// (`template class drivers::PimplDriver<Impl>;`); everyone else sees declarations here.
#include <memory>
#include <string_view>
#include <vector>

#include "drivers/common/driver.hpp"

namespace pb::drivers {

template <class Impl>
class PimplDriver : public Driver {
 public:
  ~PimplDriver() override;

  BindResult bind_input(std::string_view channel) override;
  BindResult bind_output(std::string_view channel) override;
  void start(boost::asio::io_context& loop, DriverEvents& events) override;
  void write(ChannelId channel, double value) override;
  void flush() override;
  void release(ChannelId channel) override;
  bool set_zero(ChannelId channel) override;
  void stop() override;
  BindResult bind_text_output(std::string_view channel) override;
  void write_text(ChannelId channel, std::string_view text) override;
  void hand_over() override;

  DeviceState state() const override;
  Counters counters() const override;
  std::vector<ChannelInfo> channels() const override;
  bool offers(std::string_view channel, Direction direction) const override;
  ChannelTraits traits(std::string_view channel) const override;

 protected:
  explicit PimplDriver(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

  std::shared_ptr<Impl> impl_;  // shared with pending loop handlers, which check it is alive
};

}  // namespace pb::drivers
