#pragma once
// What the first token of an OBJ8 line is (R0a): one of the animation commands the reader
// acts on, TRIS (remembered with its block), a known OBJ8 command that is skipped, or a name
// never heard of (skipped too, with one warning per name).
#include <cstdint>
#include <string_view>

namespace pb::obj8 {

enum class Op : std::uint8_t {
  skip,     // a known non-animation OBJ8 command
  unknown,  // not an OBJ8 command we know
  tris,
  anim_begin,
  anim_end,
  rotate,
  trans,
  show,
  hide,
  rotate_begin,
  rotate_key,
  rotate_end,
  trans_begin,
  trans_key,
  trans_end,
  keyframe_loop,
};

Op classify(std::string_view first_token);
std::string_view op_name(Op op);

}  // namespace pb::obj8
