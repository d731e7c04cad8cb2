// libFuzzer target: the OBJ8 reader and everything after it. Any input must end in a model or
// in an error diagnostic, never in a crash, a hang, a leak, or an exception (the reader reports
// through Diagnostics only, so nothing is caught here: an escaping exception aborts the run).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "obj8/animation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  pb::DatarefTable names;
  pb::Diagnostics diags;
  auto model = pb::obj8::parse(text, {"fuzz.obj"}, names, diags);
  if (!model) {
    if (!diags.has_errors()) std::abort();  // nullopt promises an error saying why
    return 0;
  }
  if (diags.has_errors()) std::abort();
  for (const auto& d : diags.items()) (void)d.format();

  pb::obj8::Evaluator ev(*model);
  std::vector<double> values(names.size());
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<double>(i) * 0.37 - 1.0;
  ev.evaluate_all(values);
  std::vector<pb::DatarefId> ids(names.size());
  for (pb::DatarefId i = 0; i < ids.size(); ++i) ids[i] = i;
  for (double& v : values) v = -v * 3.1;
  ev.evaluate_changed(ids, values);
  for (pb::obj8::BlockIndex b = 0; b < model->blocks.size() && b < 64; ++b) {
    (void)ev.frame(b);
    (void)ev.visible(b);
    (void)ev.rotation_about(b, {0, 0, 1});
    (void)ev.translation_along(b, {1, 0, 0});
    (void)ev.default_axis(b);
  }
  return 0;
}
