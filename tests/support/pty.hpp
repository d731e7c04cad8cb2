#pragma once
// A pseudo-terminal standing for a USB serial device (a Maestro's command port, an Arduino):
// the test holds the master side, the code under test opens the slave by name as it opens
// /dev/ttyACM0. The master is non-blocking.
#include <fcntl.h>
#include <pty.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace pb::test {

struct Pty {
  int master = -1;
  std::string path;
  Pty() {
    int slave = -1;
    char name[128];
    if (::openpty(&master, &slave, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
    ::close(slave);  // the code under test opens it by name
    path = name;
    ::fcntl(master, F_SETFL, O_NONBLOCK);
  }
  ~Pty() {
    if (master >= 0) ::close(master);
  }
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;
  // The device unplugged: the slave reads EIO, then its /dev/pts entry is gone.
  void hang_up() {
    ::close(master);
    master = -1;
  }
  // What the code under test wrote and the master has not read yet.
  std::string read_all() const {
    std::string out;
    char buf[4096];
    for (ssize_t n; master >= 0 && (n = ::read(master, buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
    return out;
  }
};

}  // namespace pb::test
