#pragma once
// What an output does while a value it depends on is not fresh (the output guarantee: it
// shows its park value until every value it depends on has been measured since the last
// outage). Pure: the runtime asks, the output chain does it.
namespace pb {

enum class RestAction : unsigned char {
  track,  // every dependency is fresh: it follows its target (by its slew)
  park,   // it rests at its park value
  hold,   // it stays where it is
};

struct RestInputs {
  bool stopping = false;         // the panel is stopping: everything parks
  bool all_fresh = false;        // every dependency fresh
  bool any_stale = false;        // some dependency went stale (not merely never measured)
  bool in_reload_grace = false;  // just reloaded: the new drivers' first samples are on their way
  bool hold_when_stale = false;  // the output's `on_stale: hold`
};

// Stopping parks; all fresh tracks; during a reload's grace, values only not measured yet
// (none stale) hold where the previous panel left the output; `on_stale: hold` holds; the rest
// parks.
RestAction rest_action(const RestInputs& in);

}  // namespace pb
