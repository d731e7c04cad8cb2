#pragma once
// PimplDriver's calls (pimpl_driver.hpp): included by a driver's .cpp only, where its Impl is
// complete, before `template class drivers::PimplDriver<Impl>;`. An optional call the Impl
// does not offer falls back to the contract's default.
#include "drivers/common/pimpl_driver.hpp"

namespace pb::drivers {

template <class Impl>
PimplDriver<Impl>::~PimplDriver() {
  if constexpr (requires(Impl& i) { i.abandon(); }) {
    impl_->abandon();
  } else {
    impl_->events = nullptr;
    impl_->life.detach();
    if (!impl_->stopped && impl_->loop) impl_->stop();
  }
}

template <class Impl>
BindResult PimplDriver<Impl>::bind_input(std::string_view channel) {
  return impl_->bind_input(channel);
}

template <class Impl>
BindResult PimplDriver<Impl>::bind_output(std::string_view channel) {
  return impl_->bind_output(channel);
}

template <class Impl>
void PimplDriver<Impl>::start(boost::asio::io_context& loop, DriverEvents& events) {
  if constexpr (requires(Impl& i) { i.start(loop, events); }) {
    impl_->start(loop, events);
  } else {
    impl_->loop = &loop;
    impl_->events = &events;
    impl_->life.start(loop, &events);
    impl_->start();
  }
}

template <class Impl>
void PimplDriver<Impl>::write(ChannelId channel, double value) {
  impl_->write(channel, value);
}

template <class Impl>
void PimplDriver<Impl>::flush() {
  if constexpr (requires(Impl& i) { i.flush(); }) impl_->flush();
}

template <class Impl>
void PimplDriver<Impl>::release(ChannelId channel) {
  if constexpr (requires(Impl& i, ChannelId c) { i.release(c); }) impl_->release(channel);
}

template <class Impl>
bool PimplDriver<Impl>::set_zero(ChannelId channel) {
  if constexpr (requires(Impl& i, ChannelId c) { i.set_zero(c); }) return impl_->set_zero(channel);
  else return Driver::set_zero(channel);
}

template <class Impl>
void PimplDriver<Impl>::stop() {
  impl_->stop();
}

template <class Impl>
BindResult PimplDriver<Impl>::bind_text_output(std::string_view channel) {
  if constexpr (requires(Impl& i, std::string_view c) { i.bind_text_output(c); }) return impl_->bind_text_output(channel);
  else return Driver::bind_text_output(channel);
}

template <class Impl>
void PimplDriver<Impl>::write_text(ChannelId channel, std::string_view text) {
  if constexpr (requires(Impl& i, ChannelId c, std::string_view t) { i.write_text(c, t); }) impl_->write_text(channel, text);
}

template <class Impl>
void PimplDriver<Impl>::hand_over() {
  if constexpr (requires(Impl& i) { i.hand_over(); }) impl_->hand_over();
  else Driver::hand_over();
}

template <class Impl>
DeviceState PimplDriver<Impl>::state() const {
  return impl_->state();
}

template <class Impl>
Counters PimplDriver<Impl>::counters() const {
  return impl_->counters();
}

template <class Impl>
std::vector<ChannelInfo> PimplDriver<Impl>::channels() const {
  return impl_->channels();
}

template <class Impl>
bool PimplDriver<Impl>::offers(std::string_view channel, Direction direction) const {
  if constexpr (requires(const Impl& i, std::string_view c, Direction d) { i.offers(c, d); }) return impl_->offers(channel, direction);
  else return Driver::offers(channel, direction);
}

template <class Impl>
ChannelTraits PimplDriver<Impl>::traits(std::string_view channel) const {
  if constexpr (requires(const Impl& i, std::string_view c) { i.traits(c); }) return impl_->traits(channel);
  else return Driver::traits(channel);
}

}  // namespace pb::drivers
