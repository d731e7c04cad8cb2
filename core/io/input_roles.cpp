#include "io/input_roles.hpp"

#include <algorithm>

namespace pb {

InputRoles::InputRoles(std::uint32_t roles, bool held)
    : seen_(std::max<std::uint32_t>(roles, 1), 0), pressed_(4 > roles ? 4 : roles, 0), unseen_(roles), held_(held) {}

InputRoles::Step InputRoles::on_sample(std::uint32_t role, double value) {
  Step s;
  if (role < seen_.size() && !held_ && !seen_[role]) {
    seen_[role] = 1;
    s.completes = --unseen_ == 0;
  }
  s.press = value != 0;
  if (role < pressed_.size()) {
    s.edge = s.press && !pressed_[role];
    pressed_[role] = s.press;
  }
  return s;
}

void InputRoles::outage() {
  std::fill(seen_.begin(), seen_.end(), 0);
  unseen_ = static_cast<std::uint32_t>(seen_.size());
}

}  // namespace pb
