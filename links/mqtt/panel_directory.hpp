#pragma once
// What the cockpit's other panels announce (their retained status and gives), seen from this
// panel: who publishes each dataref it takes (so a value can be judged by its publisher being
// online), and which datarefs two or more panels publish (a configuration error worth naming).
//
// Pure: fed from the messages, queried by slot (the positions of the link's gives and takes).
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace pb::mqtt {

class PanelDirectory {
 public:
  // This panel and its own datarefs; what is known of the others is kept.
  void set_own(std::string panel, const std::vector<std::string>& gives, const std::vector<std::string>& takes);
  const std::string& own() const { return own_; }

  // Panel P's status ("online" true, "offline" false, deleted nullopt). Returns the take slots P
  // publishes (their freshness may change with it).
  const std::vector<std::size_t>& set_status(std::string_view panel, std::optional<bool> online);
  // The datarefs panel P gives now (its whole list).
  void set_gives(std::string_view panel, const std::vector<std::string>& names);
  // A new connection: every other panel's retained messages come again.
  void forget_others();

  // True when nobody announces the take (a publisher without gives: Node-RED, Home Assistant,
  // mosquitto_pub), or one of the panels that give it is online.
  bool publisher_online(std::size_t take) const;
  // The panels whose gives list the take, sorted.
  std::vector<std::string> publishers(std::size_t take) const;
  // The other panels whose gives list one of ours, sorted.
  std::vector<std::string> other_givers(std::size_t give) const;

  struct Conflict {
    std::string dataref;
    std::vector<std::string> panels;  // sorted; this panel among them if it gives the dataref
  };
  // Datarefs of ours (given or taken) that two or more panels give, each new set of panels once.
  std::vector<Conflict> take_conflicts();

 private:
  struct Panel {
    std::optional<bool> online;
    std::vector<std::string> gives;
  };
  std::vector<std::string> givers_of(const std::string& dataref) const;

  std::string own_;
  std::vector<std::string> own_gives_;
  std::vector<std::string> own_takes_;
  std::unordered_map<std::string, std::size_t> give_slot_, take_slot_;
  std::map<std::string, Panel, std::less<>> panels_;               // the others, by name
  std::unordered_map<std::string, std::set<std::string>> givers_;  // dataref -> other panels giving it
  std::set<std::string> to_judge_;                                 // datarefs whose givers changed
  std::map<std::string, std::vector<std::string>> reported_;       // conflicts already told
  std::vector<std::size_t> affected_;
};

}  // namespace pb::mqtt
