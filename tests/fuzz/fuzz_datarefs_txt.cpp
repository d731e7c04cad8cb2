// libFuzzer: X-Plane's DataRefs.txt (what `check --datarefs` reads) from bytes. parse() must
// give a table or an error, and every entry it keeps is found by its name.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "dataref/datarefs_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  pb::Diagnostics diags;
  const auto f = pb::DatarefsFile::parse(text, "DataRefs.txt", diags);
  if (!f) {
    if (!diags.has_errors()) __builtin_trap();  // refused without saying why
    return 0;
  }
  for (const auto& e : f->all()) {
    if (e.name.empty() || e.array_size < 0) __builtin_trap();
    const auto* found = f->find(e.name);
    if (!found || found->name != e.name) __builtin_trap();
  }
  return 0;
}
