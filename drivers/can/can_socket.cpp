#include "drivers/can/can_socket.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace pb::can {

int open_can_socket(const std::string& interface, bool fd_frames, const std::vector<KernelFilter>& filters,
                    std::string& why) {
  const int s = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0) {
    why = std::string("socket(PF_CAN): ") + std::strerror(errno);
    // Refused by the service's RestrictAddressFamilies, or no CAN support in the kernel.
    if (errno == EAFNOSUPPORT)
      why += " (under systemd: install the drop-in can.conf for this instance, `panelbridge udev-rules --config FILE` "
             "says how; otherwise load the kernel's CAN support: modprobe can-raw)";
    return -1;
  }
  auto fail = [&](const std::string& what) {
    why = what + ": " + std::strerror(errno);
    ::close(s);
    return -1;
  };
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(s, SIOCGIFINDEX, &ifr) < 0) return fail("interface " + interface);
  const int index = ifr.ifr_ifindex;
  // bind() succeeds on a down interface; a down interface is offline, not online-and-silent.
  if (::ioctl(s, SIOCGIFFLAGS, &ifr) < 0) return fail("interface " + interface + " flags");
  if (!(ifr.ifr_flags & IFF_UP)) {
    errno = ENETDOWN;
    return fail("interface " + interface);
  }
  std::vector<can_filter> f;
  for (const auto& k : filters) f.push_back({k.id, k.mask});
  // Zero filters receive nothing: a panel that only writes gets no frames to wake it.
  if (::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, f.empty() ? nullptr : f.data(),
                   static_cast<socklen_t>(f.size() * sizeof(can_filter))) < 0)
    return fail("CAN_RAW_FILTER");
  const can_err_mask_t errors = CAN_ERR_MASK;
  if (::setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors) < 0) return fail("CAN_RAW_ERR_FILTER");
  if (fd_frames) {
    const int on = 1;
    if (::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0) return fail("CAN_RAW_FD_FRAMES");
  }
  // A burst of frames must wait in the socket while the loop is busy elsewhere: ask for a large
  // receive buffer (the kernel caps it at net.core.rmem_max; best effort, so no error).
  const int rcvbuf = 8 << 20;
  ::setsockopt(s, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = index;
  if (::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) return fail("bind " + interface);
  return s;
}

}  // namespace pb::can
