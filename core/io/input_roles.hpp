#pragma once
// What one sample of one of an input's channels means for the input (the roles: a selector's
// positions, an encoder's a/b/up/down lines, a switch's one channel): whether it is a press
// edge (0 -> non-zero), and whether it completes the input's measurement since the last outage
// (a selector is measured again only once every position has reported). Pure.
#include <cstdint>
#include <vector>

namespace pb {

class InputRoles {
 public:
  // `held`: the input holds its state in the panel (a toggle, an encoder): it is never waiting
  // for a measurement, so no sample completes one.
  InputRoles(std::uint32_t roles, bool held);

  struct Step {
    bool press = false;      // the channel is non-zero now
    bool edge = false;       // ... and was not before
    bool completes = false;  // the last role it waited for since the outage
  };
  Step on_sample(std::uint32_t role, double value);
  // The device or channel lost it: every role must report again.
  void outage();
  bool measured() const { return unseen_ == 0; }

 private:
  std::vector<char> seen_, pressed_;
  std::uint32_t unseen_ = 0;
  bool held_ = false;
};

// Inline: once per sample (issue 28).
inline InputRoles::Step InputRoles::on_sample(std::uint32_t role, double value) {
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

// A toggle that follows the sim (a click in the 3-D cockpit flips the same dataref) has no
// position of its own: only a press changes it. Its other reports (the idle value at start, a
// release) must not overwrite the sim's state.
inline bool follower_keeps_sims_state(bool follows_sim, bool is_toggle, bool pressed_now) {
  return follows_sim && is_toggle && !pressed_now;
}

}  // namespace pb
