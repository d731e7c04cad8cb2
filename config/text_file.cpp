#include "config/text_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace pb::config {

namespace {

std::string size_text(std::uintmax_t bytes) {
  char b[64];
  std::snprintf(b, sizeof b, "%.1f MiB (%ju bytes)", static_cast<double>(bytes) / (1u << 20), bytes);
  return b;
}

std::string limit_text(std::uintmax_t bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%ju MiB", bytes >> 20);
  return b;
}

const char* kind_of(mode_t m) {
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a pipe";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::optional<std::string> read_text_file(const std::string& path, const TextFileRules& rules, std::string* why) {
  const std::string what(rules.what);
  auto fail = [&](std::string reason) -> std::optional<std::string> {
    *why = std::move(reason);
    return std::nullopt;
  };
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return fail("cannot open the " + what + ": " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) return fail("is a directory, not a " + what + " (name a file in it)");
  if (!S_ISREG(st.st_mode)) return fail("is " + std::string(kind_of(st.st_mode)) + ", not a " + what);
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  if (size > rules.max_bytes)
    return fail("the " + what + " is " + size_text(size) + ", over the " + limit_text(rules.max_bytes) +
                " limit for a " + what + " (is it the right file?)");
  Fd f;
  f.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (f.fd < 0) return fail("cannot open the " + what + ": " + std::strerror(errno));
  std::string text;
  text.resize(static_cast<std::size_t>(size));
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(f.fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return fail("cannot read the " + what + ": " + std::strerror(errno));
    if (n == 0) break;  // it shrank while we read
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  if (text.empty() && !rules.allow_empty) return fail("the " + what + " is empty (0 bytes)");
  if (rules.refuse_nul)
    if (const auto nul = text.find('\0'); nul != std::string::npos)
      return fail("the " + what + " is binary, not text (a NUL byte at offset " + std::to_string(nul) + ")");
  return text;
}

}  // namespace pb::config
