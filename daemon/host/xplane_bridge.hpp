#pragma once
// The X-Plane link in a running panel: it belongs to the host (it outlives reloads, so a reload
// only subscribes what was added and unsubscribes what was removed), and it feeds whichever
// PanelRuntime is current: sim values onto the bus, local datarefs and commands out.
//
// Two transports: UDP (links/xplane/udp) carries the numbers both ways, fast; with
// `web: { url }` X-Plane's local Web API (links/xplane/web) holds commands (hold: true) and
// brings the texts (byte datarefs). Without it a text comes over UDP element by element and a
// held command fires once. Either way the bridge knows the aircraft that is loaded (acf_ICAO).
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "daemon/runtime/panel_runtime.hpp"
#include "daemon/host/sim_link_reporter.hpp"
#include "links/xplane/udp/text_elements.hpp"
#include "links/xplane/udp/xplane_config.hpp"
#include "links/xplane/udp/xplane_link.hpp"
#include "links/xplane/web/web_api_link.hpp"

namespace pb::daemon {

// The dataref that names the aircraft: its ICAO type designator ("C172", "B738").
inline constexpr const char* kAircraftIcao = "sim/aircraft/view/acf_ICAO";
// The Web API comes back by itself: first after half a second, then at most every 10 s.
inline const config::Reconnect kWebReconnect{std::chrono::milliseconds(500), std::chrono::milliseconds(10000)};

class XPlaneBridge final : public SimLink, public xplane::LinkListener {
 public:
  XPlaneBridge(boost::asio::io_context& loop, xplane::XPlaneConfig config);
  ~XPlaneBridge() override;
  // Starts the link; nullopt or why it could not (the panel runs on, the link retries).
  std::optional<std::string> start();
  // Points the link at a (new) runtime: subscriptions follow what it reads, and what the sim
  // last sent for a dataref it still reads is set on its bus. On a reload, call it before the
  // new runtime's start(): its first evaluation then sees the sim's values and the link's state.
  // Commands held for the previous runtime stay held for the new one's buttons that hold them
  // (until released); the others end.
  void attach(PanelRuntime& runtime);
  void detach();
  // Ends every held command, unsubscribes everything.
  void stop();
  xplane::XPlaneLink& link() { return *link_; }
  // The link's state in words: "waiting for a beacon on ...", "live (HOST:PORT)", "stale for N s";
  // then the Web API's ("; Web API connected to ...") and the aircraft ("; aircraft C172").
  std::string state_text() const;
  // Its state and counters for the web console's page.
  nlohmann::json status_json() const;
  // The loaded aircraft's acf_ICAO; "" while not known (never read, or lost with the link).

  // SimLink
  void write_dataref(const std::string& name, double value) override;
  void send_command(const std::string& command) override;
  std::optional<std::string> begin_command(const std::string& command) override;
  void end_command(const std::string& command) override;
  // LinkListener (UDP)
  void on_value(std::size_t slot, std::string_view dataref, double value) override;
  void on_values_done() override;
  void on_link_state(bool live, std::string_view why) override;
  void on_resubscribed() override;
  void on_send_failing(bool failing, std::string_view what, std::string_view advice) override;

 private:
  // The Web API's listener (its callbacks' names are the UDP link's too).
  struct WebListener final : xplane::web::WebApiListener {
    explicit WebListener(XPlaneBridge& b) : bridge(b) {}
    void on_link_state(bool connected, std::string_view why) override;
    void on_text(std::size_t slot, std::string_view text) override;
    void on_outage() override;
    void on_problem(std::string_view what) override;
    XPlaneBridge& bridge;
  };
  // A text dataref: the runtime's (it shows it with %s) or only the bridge's (acf_ICAO).
  struct Text {
    std::string name;
    DatarefId id = kNoDataref;               // in the runtime; kNoDataref: the bridge's own
    int length = 0;                          // bytes read over UDP
    std::optional<xplane::TextElements> udp;  // over UDP: its elements (without the Web API)
    std::string value;                       // the last whole value
    bool whole = false;                      // ... since the last outage
  };
  void set_texts(PanelRuntime& runtime);
  void on_text(std::size_t text, std::string_view value);  // a whole text came
  void texts_lost();   // what brought them went away: each must come whole again
  void holds_lost();   // the Web API let go of every held command
  std::vector<std::string> held_commands_of(const PanelRuntime& runtime) const;

  xplane::XPlaneConfig config_;
  std::unique_ptr<xplane::XPlaneLink> link_;
  WebListener web_listener_{*this};
  std::unique_ptr<xplane::web::WebApiLink> web_;  // with `web:` only
  // The log says what the link waits for at start, then every 30 s while nothing comes.
  SimLinkReporter reporter_;
  PanelRuntime* runtime_ = nullptr;
  std::vector<DatarefId> slot_ids_;  // subscription slot -> dataref id in the runtime
  // The sim's last value per slot (NaN: none yet). A reload hands the kept datarefs' values to
  // the new runtime, so its gauges do not park or read 0 until the next packet.
  std::vector<std::string> slot_names_;
  std::vector<double> slot_values_;
  // UDP slots past slot_names_: text elements (text, element).
  std::vector<std::pair<std::uint32_t, int>> element_slots_;
  std::vector<Text> texts_;
  // The values of the packet being delivered (reserved for the most one RREF answer holds).
  std::vector<std::pair<DatarefId, double>> packet_;
  // Held commands: how many buttons hold each (it ends when the last lets go).
  std::map<std::string, int> held_;
  std::string aircraft_;
  bool aircraft_known_ = false;  // acf_ICAO came whole since the texts were last lost
  std::string web_problem_;  // the Web API's last problem, shown until it connects again
};

}  // namespace pb::daemon
