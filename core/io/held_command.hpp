#pragma once
// A button that holds an X-Plane command while it is pressed (`hold: true`: a starter key, a
// trim switch): when to begin it and when to end it. Pure.
//
// The one rule that makes it safe: a command is begun only by a press that this panel saw
// start, after a release. So it is never begun by itself: not when the link comes up or
// X-Plane restarts while the key is held (the link let go: lost()), not when a device comes
// back with the key held (outage()), not on a reload (the new input starts disarmed, or
// adopts a hold the old one had: adopt()). At power-on nothing was held before: the first
// press begins it.
namespace pb {

class HeldCommand {
 public:
  enum class Action { none, begin, end };

  // `armed`: a press begins the command at once (power-on); else a release must come first.
  explicit HeldCommand(bool armed = true) : state_(armed ? State::armed : State::disarmed) {}

  // One sample of the button: begin on a press when armed, end on the release of a hold.
  Action on_sample(bool pressed);
  // The button is no longer measured (its device went offline, its channel stale): a hold
  // ends, and the next press must follow a release.
  Action outage();
  // The command was not begun (no link, X-Plane lacks it) or the link let go of every held
  // command (a lost socket, an X-Plane restart): not holding, and no begin until a release.
  void refused() { state_ = State::disarmed; }
  void lost() { state_ = State::disarmed; }
  // A reload: the previous panel held this command with this button; it is held on until
  // the button's first report says released.
  void adopt() { state_ = State::holding; }

  bool holding() const { return state_ == State::holding; }
  bool armed() const { return state_ == State::armed; }

 private:
  enum class State { disarmed, armed, holding };
  State state_;
};

}  // namespace pb
