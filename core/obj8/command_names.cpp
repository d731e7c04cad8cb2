#include "obj8/command_names.hpp"

#include <algorithm>
#include <array>

namespace pb::obj8 {

namespace {

struct Named {
  std::string_view name;
  Op op;
};

constexpr std::array<Named, 14> kAnim{{
    {"ANIM_begin", Op::anim_begin},
    {"ANIM_end", Op::anim_end},
    {"ANIM_rotate", Op::rotate},
    {"ANIM_trans", Op::trans},
    {"ANIM_show", Op::show},
    {"ANIM_hide", Op::hide},
    {"ANIM_rotate_begin", Op::rotate_begin},
    {"ANIM_rotate_key", Op::rotate_key},
    {"ANIM_rotate_end", Op::rotate_end},
    {"ANIM_trans_begin", Op::trans_begin},
    {"ANIM_trans_key", Op::trans_key},
    {"ANIM_trans_end", Op::trans_end},
    {"ANIM_keyframe_loop", Op::keyframe_loop},
    {"TRIS", Op::tris},
}};

// Whole families of OBJ8 commands (R0a names ATTR_*, LIGHT_*, GLOBAL_*, TEXTURE*).
constexpr std::array<std::string_view, 6> kPrefixes{"ATTR_", "GLOBAL_", "LIGHT_", "TEXTURE", "DECAL", "SMOKE_"};

// Sorted: binary searched. Header lines, geometry, and the scenery/aircraft extras of OBJ8.
constexpr std::array<std::string_view, 27> kKnown{
    "800",          "A",         "BLEND_GLASS",      "BUMP_LEVEL",    "COCKPIT_REGION",
    "DEBUG",        "ELSE",      "EMITTER",          "ENDIF",         "EXPORT",
    "I",            "IDX",       "IDX10",            "IF",            "LIGHTS",
    "LINES",        "MAGNET",    "NORMAL_METALNESS", "OBJ",           "PARTICLE_SYSTEM",
    "POINT_COUNTS", "RAIN_scale", "REQUIRE_DRY",     "REQUIRE_WET",   "SLOPE_LIMIT",
    "SPECULAR",     "TILTED",
};
constexpr std::array<std::string_view, 4> kKnownMore{"VLIGHT", "VLINE", "VT", "slung_load_weight"};

static_assert(std::is_sorted(kKnown.begin(), kKnown.end()), "kKnown is binary searched");

}  // namespace

Op classify(std::string_view t) {
  // The overwhelmingly common lines first: they decide the skip speed.
  if (t == "VT" || t == "IDX10" || t == "IDX") return Op::skip;
  if (t.starts_with("ANIM_") || t == "TRIS") {
    for (const auto& a : kAnim)
      if (a.name == t) return a.op;
    return Op::unknown;
  }
  for (auto p : kPrefixes)
    if (t.starts_with(p)) return Op::skip;
  if (std::binary_search(kKnown.begin(), kKnown.end(), t)) return Op::skip;
  for (auto k : kKnownMore)
    if (k == t) return Op::skip;
  return Op::unknown;
}

std::string_view op_name(Op op) {
  for (const auto& a : kAnim)
    if (a.op == op) return a.name;
  return "?";
}

}  // namespace pb::obj8
