#include "io/rest_policy.hpp"

namespace pb {

RestAction rest_action(const RestInputs& in) {
  if (in.stopping) return RestAction::park;
  if (in.all_fresh) return RestAction::track;
  if (in.in_reload_grace && !in.any_stale) return RestAction::hold;
  if (in.hold_when_stale) return RestAction::hold;
  return RestAction::park;
}

}  // namespace pb
