#pragma once
// Opening a raw SocketCAN socket: bound to one interface, kernel filters for the ids the panel
// reads, every error-frame class enabled (they become the device's state), non-blocking.
#include <cstdint>
#include <string>
#include <vector>

namespace pb::can {

struct KernelFilter {
  std::uint32_t id;    // with CAN_EFF_FLAG for extended ids
  std::uint32_t mask;  // with CAN_EFF_FLAG | CAN_RTR_FLAG so only data frames of that kind pass
};

// The fd, or -1 with `why` set (no such interface, interface down, no permission, ...).
int open_can_socket(const std::string& interface, bool fd_frames, const std::vector<KernelFilter>& filters,
                    std::string& why);

}  // namespace pb::can
