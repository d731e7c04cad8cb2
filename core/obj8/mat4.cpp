#include "obj8/mat4.hpp"

#include <cmath>
#include <numbers>

namespace pb::obj8 {

Mat4 identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 out{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[r * 4 + k] * b[k * 4 + c];
      out[r * 4 + c] = s;
    }
  return out;
}

Mat4 rotation(Vec3 a, double degrees) {
  // Rodrigues' formula; exact zeros and ones for multiples of 90 degrees would need special
  // cases that no output depends on (tests compare with a tolerance, R6).
  double rad = degrees * (std::numbers::pi / 180.0);
  double c = std::cos(rad), s = std::sin(rad), t = 1 - c;
  return {t * a.x * a.x + c,       t * a.x * a.y - s * a.z, t * a.x * a.z + s * a.y, 0,
          t * a.x * a.y + s * a.z, t * a.y * a.y + c,       t * a.y * a.z - s * a.x, 0,
          t * a.x * a.z - s * a.y, t * a.y * a.z + s * a.x, t * a.z * a.z + c,       0,
          0,                       0,                       0,                       1};
}

Mat4 translation(Vec3 o) { return {1, 0, 0, o.x, 0, 1, 0, o.y, 0, 0, 1, o.z, 0, 0, 0, 1}; }

double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

std::optional<Vec3> normalised(Vec3 v) {
  double len = std::hypot(v.x, v.y, v.z);
  if (!(len > 0) || !std::isfinite(len)) return std::nullopt;
  return Vec3{v.x / len, v.y / len, v.z / len};
}

}  // namespace pb::obj8
