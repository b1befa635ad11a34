#pragma once
// Carrying contact history (shear force, bond force and moments, rolling moment) from the
// previous contact plane into the current one (PHYSICS.md section 1, (a) and (b)):
// (a) the minimal rotation that maps n_old onto n_new (exact Rodrigues form, no trig), then
// (b) the twist about n_new by 1/2 (w1 + w2).n dt (classic PFC/Cundall form).
#include <cmath>

#include "furrow/dem/vec3.h"

namespace furrow::dem::detail {

struct FrameRotation {
  // n_new; k = n_old x n_new; c = n_old . n_new; inv_1pc = 1 / (1 + c); tc, ts = cos, sin of
  // the twist angle. Public: the contact pass keeps these parts in per-lane arrays.
  Vec3 n, k;
  double c = 1, inv_1pc = 0.5, tc = 1, ts = 0;

  // n_old may be zero (a new contact: nothing to carry, identity).
  FrameRotation(const Vec3& n_old, const Vec3& n_new, double twist_angle)
      : FrameRotation(series(n_old, n_new, twist_angle)) {
    if (!in_series_range(twist_angle)) refine(twist_angle);
  }
  FrameRotation(const Vec3& n_new, const Vec3& k_, double c_, double inv_1pc_, double tc_,
                double ts_)
      : n(n_new), k(k_), c(c_), inv_1pc(inv_1pc_), tc(tc_), ts(ts_) {}

  // The series forms alone, branch-free (selects only), so that the contact pass can evaluate
  // it in SIMD lanes over a batch of contacts; exact to < 1e-16 while in_series_range(),
  // otherwise refine() replaces what is out of range with the exact functions.
  // 1 / (1 + c) = 0.5 / (1 - u), u = (1 - c) / 2: the normal turns by ~1e-4 rad a step, so
  // u ~ 1e-9 and the series to u^4 is exact to < 1e-16 while u < 2.5e-4.
  // cos and sin of the twist: |phi| is ~ w dt << 1e-2, where the truncation error of the series
  // below is under 1e-15 (its coefficients as products with rounded reciprocals, not divisions:
  // three divisions a contact saved; the terms they round are < 1e-8 of the sums they enter).
  [[gnu::always_inline]] static FrameRotation series(const Vec3& n_old, const Vec3& n_new, double twist_angle) {
    const bool fresh = (n_old.x == 0) & (n_old.y == 0) & (n_old.z == 0);
    const Vec3 kk = cross(n_old, n_new);
    // n_old = 0: the dot product is 0 and c = 1 (written as a sum, not a select, so that the
    // range test below stays a plain comparison for the vectoriser)
    const double cc = dot(n_old, n_new) + (fresh ? 1.0 : 0.0);
    const double u = 0.5 * (1.0 - cc);
    const double p = twist_angle, p2 = p * p;
    return FrameRotation(n_new, Vec3{fresh ? 0.0 : kk.x, fresh ? 0.0 : kk.y, fresh ? 0.0 : kk.z},
                         cc, 0.5 * (1 + u * (1 + u * (1 + u * (1 + u)))),
                         1 - p2 * 0.5 + p2 * p2 * (1.0 / 24),
                         p * (1 - p2 * (1.0 / 6) + p2 * p2 * (1.0 / 120)));
  }
  [[gnu::always_inline]] bool in_series_range(double twist_angle) const {
    return (0.5 * (1.0 - c) < 2.5e-4) & (twist_angle * twist_angle < 1e-4);
  }
  void refine(double twist_angle) {
    // Antiparallel normals cannot arise within one step of a resolved contact; guard anyway.
    if (!(0.5 * (1.0 - c) < 2.5e-4)) inv_1pc = c > -1 + 1e-12 ? 1.0 / (1.0 + c) : 0.0;
    if (!(twist_angle * twist_angle < 1e-4)) {
      tc = std::cos(twist_angle);
      ts = std::sin(twist_angle);
    }
  }

  [[gnu::always_inline]] Vec3 apply(const Vec3& v) const {
    Vec3 r = v * c + cross(k, v) + k * (dot(k, v) * inv_1pc);
    // twist about n (Rodrigues)
    const double nr = dot(n, r);
    r = r * tc + cross(n, r) * ts + n * (nr * (1 - tc));
    return r;
  }
  // For vectors that must lie in the contact plane (shear forces): also drop round-off.
  [[gnu::always_inline]] Vec3 apply_in_plane(const Vec3& v) const {
    Vec3 r = apply(v);
    return r - n * dot(r, n);
  }
};

}  // namespace furrow::dem::detail
