#pragma once
// Reading a file the panel names (the panel file itself, an .obj, X-Plane's DataRefs.txt),
// with one clear one-line reason for each odd case a user meets: a directory, a missing or
// unreadable file (the system's reason), an empty file, a binary file, a file too large to be
// what was meant.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace pb::config {

// A panel file is a page or two of YAML; 4 MiB is far past any real one and small enough that
// a wrong file (a log, an image, /var/log/syslog) is refused before it is parsed.
inline constexpr std::uintmax_t kMaxPanelFileBytes = 4u << 20;
// Real cockpit .obj files run to tens of MiB (geometry); the animation reader skips it fast.
inline constexpr std::uintmax_t kMaxObjFileBytes = 256u << 20;
// X-Plane 12's DataRefs.txt is about 2 MiB.
inline constexpr std::uintmax_t kMaxDatarefsFileBytes = 32u << 20;

struct TextFileRules {
  std::string_view what;         // "panel file", ".obj file": named in the messages
  std::uintmax_t max_bytes = kMaxPanelFileBytes;  // whole MiB
  bool allow_empty = false;
  bool refuse_nul = true;        // a NUL byte means binary data, not text
};

// The file's bytes, or nullopt with *why set to the reason (without the path), e.g.
// "cannot open the panel file: No such file or directory".
std::optional<std::string> read_text_file(const std::string& path, const TextFileRules& rules, std::string* why);

}  // namespace pb::config
