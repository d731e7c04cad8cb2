#include "io/input_roles.hpp"

#include <algorithm>

namespace pb {

InputRoles::InputRoles(std::uint32_t roles, bool held)
    : seen_(std::max<std::uint32_t>(roles, 1), 0), pressed_(4 > roles ? 4 : roles, 0), unseen_(roles), held_(held) {}

void InputRoles::outage() {
  std::fill(seen_.begin(), seen_.end(), 0);
  unseen_ = static_cast<std::uint32_t>(seen_.size());
}

}  // namespace pb
