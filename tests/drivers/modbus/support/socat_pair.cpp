#include "socat_pair.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

namespace pb::modbus::testing {

SocatPair::SocatPair(std::string dir) : a_(dir + "/a"), b_(dir + "/b") {}

SocatPair::~SocatPair() { kill(); }

bool SocatPair::start() {
  kill();
  ::unlink(a_.c_str());
  ::unlink(b_.c_str());
  const std::string left = "pty,raw,echo=0,link=" + a_;
  const std::string right = "pty,raw,echo=0,link=" + b_;
  pid_ = ::fork();
  if (pid_ == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 2);
    ::execlp("socat", "socat", "-d", "-d", left.c_str(), right.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  if (pid_ < 0) return false;
  struct stat st{};
  for (int i = 0; i < 500; ++i) {
    if (::stat(a_.c_str(), &st) == 0 && ::stat(b_.c_str(), &st) == 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

void SocatPair::kill() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
  // socat removes its links on a clean exit; make sure, so a restart cannot race old ones.
  ::unlink(a_.c_str());
  ::unlink(b_.c_str());
}

}  // namespace pb::modbus::testing
