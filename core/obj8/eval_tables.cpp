#include "obj8/eval_tables.hpp"

namespace pb::obj8::detail {

namespace {

template <class Y>
void add_table(Programs<Y>& p, const Command& c, std::uint32_t out, Y (*output)(const Vec3&)) {
  p.tables.push_back({c.dataref, out, static_cast<std::uint32_t>(p.knots.size()), static_cast<std::uint32_t>(c.keys.size()), c.loop});
  for (const Key& k : c.keys) p.knots.push_back({k.input, output(k.output)});
}

double angle_of(const Vec3& o) { return o.x; }
Vec3 offset_of(const Vec3& o) { return o; }

}  // namespace

EvalTables::EvalTables(const AnimModel& model) {
  command.reserve(model.commands.size());
  for (const Command& c : model.commands) {
    switch (c.kind) {
      case CommandKind::rotate:
        command.push_back({c.kind, static_cast<std::uint32_t>(angles.tables.size()), n_angles});
        add_table(angles, c, n_angles++, angle_of);
        break;
      case CommandKind::translate:
        command.push_back({c.kind, static_cast<std::uint32_t>(offsets.tables.size()), n_offsets});
        add_table(offsets, c, n_offsets++, offset_of);
        break;
      case CommandKind::show:
      case CommandKind::hide: {
        auto slot = static_cast<std::uint32_t>(ranges.size());
        command.push_back({c.kind, slot, slot});
        ranges.push_back({c.dataref, c.kind == CommandKind::show, c.show_lo, c.show_hi, c.loop});
        break;
      }
    }
  }
}

}  // namespace pb::obj8::detail
