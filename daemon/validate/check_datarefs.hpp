#pragma once
// `check --datarefs FILE` and `sim: { xplane: { datarefs: FILE } }`: the panel's datarefs
// against X-Plane's DataRefs.txt. Errors: an unknown sim/ name (with "did you mean"), a write
// (an input's to:) to a dataref X-Plane does not let anyone write, an index past an array's
// end or on a dataref that is no array, a text output's
// number format on a byte[N] (a text) or %s on a number, a `length:` past N. Warnings: a whole array read without [i]; a name
// outside sim/ close to a sim/ one (other names are plugins' and not in the file); an .obj
// file's unknown names (the aircraft's file, not the panel's).
#include <string>

#include "config/panel_config.hpp"

namespace pb::daemon {

// `path` is read here; a file that cannot be read is an error at `named_at` (where the panel
// names it, or the command line's FILE with no line).
void check_datarefs(const config::PanelConfig& panel, const std::string& path, const SourcePos& named_at,
                    Diagnostics& diags);

}  // namespace pb::daemon
