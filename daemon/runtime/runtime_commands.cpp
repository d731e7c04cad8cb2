// PanelRuntime: command buttons. `command:` fires an X-Plane command once per press;
// `hold: true` holds it while the button is pressed (core/io/held_command decides when: never
// begun by itself, ended at release, at an outage of the button, at a reload without it).
#include "daemon/runtime/runtime_parts.hpp"
#include "daemon/service/log.hpp"

namespace pb::daemon {

void PanelRuntime::on_command_sample(Input& in, const InputRoles::Step& step) {
  if (in.hold) hold_action(in, in.hold->on_sample(step.press));
  else if (step.edge && link_) link_->send_command(in.spec->command);
}

void PanelRuntime::hold_action(Input& in, HeldCommand::Action action) {
  const std::string& command = in.spec->command;
  switch (action) {
    case HeldCommand::Action::none: return;
    case HeldCommand::Action::begin: {
      auto refused = link_ ? link_->begin_command(command) : std::optional<std::string>("the panel has no X-Plane link");
      if (!refused) {
        in.value = 1;
        return;
      }
      in.hold->refused();
      // Said at every refused press (a person's pace): the key does nothing, the log says why.
      last_error_ = "input " + in.label + ": " + command + " not held: " + *refused;
      log::warning(last_error_ + " (release the key and press it again once that is fixed)");
      return;
    }
    case HeldCommand::Action::end:
      in.value = 0;
      if (link_) link_->end_command(command);
      return;
  }
}

std::size_t PanelRuntime::adopt_hold(const std::string& command) {
  std::size_t n = 0;
  for (auto& in : inputs_)
    if (in->hold && !in->hold->holding() && in->spec->command == command) {
      in->hold->adopt();
      in->value = 1;
      ++n;
    }
  return n;
}

void PanelRuntime::on_holds_lost() {
  for (auto& in : inputs_)
    if (in->hold && in->hold->holding()) {
      in->hold->lost();
      in->value = 0;
    }
}

std::vector<std::string> PanelRuntime::held_commands() const {
  std::vector<std::string> held;
  for (const auto& in : inputs_)
    if (in->hold && in->hold->holding()) held.push_back(in->spec->command);
  return held;
}

}  // namespace pb::daemon
