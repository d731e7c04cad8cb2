#pragma once
// For the sd_notify tests: the service manager's end of NOTIFY_SOCKET, a datagram socket bound
// at DIR/notify in a fresh /tmp/PREFIX-XXXXXX (mkdtemp keeps the path short: a socket's path
// has 108 bytes).
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <string>

namespace pb::test {

// The bound socket, or -1 (`dir` then says how far it got: empty when mkdtemp failed).
inline int bind_notify_socket(const std::string& prefix, std::string& dir) {
  std::string tmpl = "/tmp/" + prefix + "-XXXXXX";
  if (!mkdtemp(tmpl.data())) return -1;
  dir = tmpl;
  const int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  (dir + "/notify").copy(addr.sun_path, sizeof addr.sun_path - 1);
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

}  // namespace pb::test
