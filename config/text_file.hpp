#pragma once
// Reading a file the panel names (the panel file itself, an .obj, X-Plane's DataRefs.txt),
// with one clear one-line reason for each odd case a user meets: a directory, a missing or
// unreadable file (the system's reason), an empty file, a binary file, a file too large to be
// what was meant.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "config/limits.hpp"

namespace pb::config {

// The size limits (kMaxPanelFileBytes, kMaxObjFileBytes, kMaxDatarefsFileBytes) live with the
// others in config/limits.hpp.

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
