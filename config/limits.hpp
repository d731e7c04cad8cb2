#pragma once
// What a user file may make the daemon do: every limit on the size of what it reads, in one
// place, each with the reason for its value. A file past a limit is refused with an error at
// FILE:LINE:COL naming the limit and what to change; the values are far past any real panel
// and small enough that a wrong or hostile file cannot exhaust memory, stack or the loop.
#include <cstddef>
#include <cstdint>

namespace pb::config {

// A panel file is a page or two of YAML; 4 MiB is far past any real one and small enough that
// a wrong file (a log, an image, /var/log/syslog) is refused before it is parsed.
inline constexpr std::uintmax_t kMaxPanelFileBytes = 4u << 20;

// Nesting of mappings and sequences. A panel file nests about 6 deep (outputs: - calibrate:
// [[0, 1000], ...]), driver settings a few more; 32 leaves room for that and stops a file
// built to run the readers' recursion deep (yaml-cpp's own parser stops only at 2000).
inline constexpr int kMaxYamlDepth = 32;

// Nodes once every alias is expanded (an alias *a repeats all that &a holds, so nested
// aliases multiply: the "billion laughs" file is a few lines). The readers walk the expanded
// tree; a real panel has a few thousand nodes, 100000 takes them well under a second.
inline constexpr std::size_t kMaxYamlNodes = 100000;

// Real cockpit .obj files run to tens of MiB (geometry); the animation reader skips it fast.
inline constexpr std::uintmax_t kMaxObjFileBytes = 256u << 20;

// Animation commands (ANIM_rotate, ANIM_trans, show/hide, key tables' owners) kept from one
// OBJ8 file. A whole aircraft cockpit has a few thousand; each is evaluated on every change
// of its dataref, so 50000 bounds the evaluator's work and memory for a file made to be huge.
inline constexpr std::size_t kMaxObjCommands = 50000;

// X-Plane 12's DataRefs.txt is about 2 MiB.
inline constexpr std::uintmax_t kMaxDatarefsFileBytes = 32u << 20;

// Per panel. One systemd instance serves one panel (a quadrant, an overhead section); the
// biggest home-cockpit panels have a few hundred controls. Each input and output is handled
// every loop turn it changes, and each dataref is one X-Plane subscription (RREF, answered
// every frame at the panel's rate), so these bound the loop's turn and the UDP traffic.
inline constexpr std::size_t kMaxInputs = 2048;
inline constexpr std::size_t kMaxOutputs = 2048;  // outputs: and text outputs together
inline constexpr std::size_t kMaxChannels = 4096;  // distinct device channels the panel names
inline constexpr std::size_t kMaxDatarefs = 4096;  // distinct datarefs, those of .obj files too

}  // namespace pb::config
