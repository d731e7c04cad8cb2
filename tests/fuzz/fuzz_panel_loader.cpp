// libFuzzer: a whole panel file from bytes through the loader (YAML, the nesting and alias
// limits, every section, anim: snippets through the OBJ8 parser, the per-panel limits).
// load_panel_text must load or say why at a place; never crash, hang or read out of bounds.
// (Driver settings are read by the daemon's registry, not here.)
#include <cstddef>
#include <cstdint>
#include <string>

#include "config/panel_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  pb::Diagnostics diags;
  // A path in a folder that does not exist: an obj: file named by the input is never found.
  auto cfg = pb::config::load_panel_text(text, "/nonexistent-pb-fuzz/p.yaml", diags);
  if (cfg && diags.has_errors()) __builtin_trap();   // loaded despite an error
  if (!cfg && !diags.has_errors()) __builtin_trap();  // refused without saying why
  for (const auto& d : diags.items()) {
    if (d.message.empty()) __builtin_trap();
    (void)d.format();
  }
  return 0;
}
