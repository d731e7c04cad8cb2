#include "io/held_command.hpp"

namespace pb {

HeldCommand::Action HeldCommand::on_sample(bool pressed) {
  switch (state_) {
    case State::holding:
      if (pressed) return Action::none;
      state_ = State::armed;
      return Action::end;
    case State::armed:
      if (!pressed) return Action::none;
      state_ = State::holding;
      return Action::begin;
    case State::disarmed:
      if (!pressed) state_ = State::armed;
      return Action::none;
  }
  return Action::none;
}

HeldCommand::Action HeldCommand::outage() {
  const bool was_holding = holding();
  state_ = State::disarmed;
  return was_holding ? Action::end : Action::none;
}

}  // namespace pb
