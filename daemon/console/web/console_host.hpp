#pragma once
// What the web console needs of the process that runs the panel (the host implements it): the
// loop it serves on, the running panel, its file, reloading it, and the sim links' state for
// the page. So the console knows the host only through this, and the host owns the console
// (daemon/host links daemon/console/web, never the other way).
#include <boost/asio/io_context.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace pb::daemon {

class PanelRuntime;

class ConsoleHost {
 public:
  virtual ~ConsoleHost() = default;
  virtual boost::asio::io_context& loop() = 0;
  // The running panel (never null while the console runs).
  virtual PanelRuntime* runtime() = 0;
  virtual const std::string& config_path() const = 0;
  // Reloads with the file's new text (as SIGHUP does); false when it was refused.
  virtual bool reload() = 0;
  virtual std::uint64_t reloads() const = 0;
  // The X-Plane link's state and counters for the page (null without a sim link).
  virtual nlohmann::json sim_link_json() const = 0;
  // The share link's state, what it gives and takes (null without a share: section).
  virtual nlohmann::json share_link_json() const = 0;
};

}  // namespace pb::daemon
