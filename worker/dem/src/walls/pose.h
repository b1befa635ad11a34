#pragma once
// Rigid wall pose: x_world = origin + M x_body, M = Q(axis, angle) R0 (row-major 3x3).
#include <cmath>

#include "furrow/dem/vec3.h"

namespace furrow::dem::detail {

inline Vec3 mul(const double* m, const Vec3& v) {
  return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z,
          m[6] * v.x + m[7] * v.y + m[8] * v.z};
}
inline Vec3 mul_t(const double* m, const Vec3& v) {
  return {m[0] * v.x + m[3] * v.y + m[6] * v.z, m[1] * v.x + m[4] * v.y + m[7] * v.z,
          m[2] * v.x + m[5] * v.y + m[8] * v.z};
}
// Rotation by `angle` about unit `a` (Rodrigues), from the total angle: no compounding drift.
inline void axis_angle(const Vec3& a, double angle, double* q) {
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  q[0] = c + a.x * a.x * t;
  q[1] = a.x * a.y * t - a.z * s;
  q[2] = a.x * a.z * t + a.y * s;
  q[3] = a.y * a.x * t + a.z * s;
  q[4] = c + a.y * a.y * t;
  q[5] = a.y * a.z * t - a.x * s;
  q[6] = a.z * a.x * t - a.y * s;
  q[7] = a.z * a.y * t + a.x * s;
  q[8] = c + a.z * a.z * t;
}
inline void matmul(const double* a, const double* b, double* out) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      out[3 * r + c] = a[3 * r] * b[c] + a[3 * r + 1] * b[3 + c] + a[3 * r + 2] * b[6 + c];
}

}  // namespace furrow::dem::detail
