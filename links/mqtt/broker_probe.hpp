#pragma once
// `check --devices` for the share link: can this machine reach the broker and be accepted
// (TLS, username and password)? It connects with a client id of its own, waits for the
// broker's answer and disconnects: nothing is published, no retained topic is touched, and a
// running daemon of the same panel keeps its session.
#include <chrono>
#include <optional>
#include <string>

#include "links/mqtt/share_config.hpp"

namespace pb::mqtt {

// nullopt when the broker accepted the connection within `wait`; else the sentence of what
// failed and what to check (connect_failure.hpp's words).
std::optional<std::string> probe_broker(const ShareConfig& config, const std::string& panel,
                                        std::chrono::milliseconds wait);

}  // namespace pb::mqtt
