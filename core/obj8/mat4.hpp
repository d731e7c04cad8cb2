#pragma once
// Small 4x4 helpers for block frames (R8). Row-major storage, column vectors: m[r*4 + c],
// translation in the last column, so "post-multiply" is M = M * T (OpenGL matrix stack).
#include "obj8/animation.hpp"

namespace pb::obj8 {

Mat4 multiply(const Mat4& a, const Mat4& b);
// Right-hand rule, degrees; `axis` must be unit length.
Mat4 rotation(Vec3 axis, double degrees);
Mat4 translation(Vec3 offset);

double dot(Vec3 a, Vec3 b);
// nullopt for a zero-length or non-finite vector.
std::optional<Vec3> normalised(Vec3 v);

}  // namespace pb::obj8
