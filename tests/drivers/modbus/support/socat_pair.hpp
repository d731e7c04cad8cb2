#pragma once
// Two ptys joined by socat (`socat -d -d pty,raw,echo=0,link=A pty,raw,echo=0,link=B`): a
// serial line with a device node at each end. Killing socat makes both nodes disappear, which
// is what unplugging a USB serial adapter does to /dev/ttyUSB0.
#include <string>
#include <sys/types.h>

namespace pb::modbus::testing {

class SocatPair {
 public:
  // The links are created at `dir`/a and `dir`/b.
  explicit SocatPair(std::string dir);
  ~SocatPair();
  SocatPair(const SocatPair&) = delete;
  SocatPair& operator=(const SocatPair&) = delete;

  bool start();  // true once both nodes exist
  void kill();   // "unplug"
  const std::string& a() const { return a_; }
  const std::string& b() const { return b_; }

 private:
  std::string a_, b_;
  pid_t pid_ = -1;
};

}  // namespace pb::modbus::testing
