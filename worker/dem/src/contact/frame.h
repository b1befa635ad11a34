#pragma once
// Carrying contact history (shear force, bond force and moments, rolling moment) from the
// previous contact plane into the current one (PHYSICS.md section 1, (a) and (b)):
// (a) the minimal rotation that maps n_old onto n_new (exact Rodrigues form, no trig), then
// (b) the twist about n_new by 1/2 (w1 + w2).n dt (classic PFC/Cundall form).
#include "furrow/dem/vec3.h"

namespace furrow::dem::detail {

class FrameRotation {
 public:
  // n_old may be zero (a new contact: nothing to carry, identity).
  FrameRotation(const Vec3& n_old, const Vec3& n_new, double twist_angle) : n_(n_new) {
    if (n_old.x == 0 && n_old.y == 0 && n_old.z == 0) {
      c_ = 1;
      k_ = {};
      inv_1pc_ = 0.5;
    } else {
      k_ = cross(n_old, n_new);
      c_ = dot(n_old, n_new);
      // 1 / (1 + c) = 0.5 / (1 - u), u = (1 - c) / 2: the normal turns by ~1e-4 rad a step, so
      // u ~ 1e-9 and the series to u^4 is exact to < 1e-16 while u < 2.5e-4 (a division saved on
      // the contact pass's hot path). Antiparallel normals cannot arise within one step of a
      // resolved contact; guard anyway.
      const double u = 0.5 * (1.0 - c_);
      if (u < 2.5e-4)
        inv_1pc_ = 0.5 * (1 + u * (1 + u * (1 + u * (1 + u))));
      else
        inv_1pc_ = c_ > -1 + 1e-12 ? 1.0 / (1.0 + c_) : 0.0;
    }
    // Series for cos and sin: |phi| is ~ w dt << 1e-2, where the truncation error is below
    // 1e-15; the exact functions are used otherwise.
    const double p = twist_angle, p2 = p * p;
    if (p2 < 1e-4) {
      tc_ = 1 - p2 / 2 + p2 * p2 / 24;
      ts_ = p * (1 - p2 / 6 + p2 * p2 / 120);
    } else {
      tc_ = std::cos(p);
      ts_ = std::sin(p);
    }
  }
  Vec3 apply(const Vec3& v) const {
    Vec3 r = v * c_ + cross(k_, v) + k_ * (dot(k_, v) * inv_1pc_);
    // twist about n (Rodrigues)
    const double nr = dot(n_, r);
    r = r * tc_ + cross(n_, r) * ts_ + n_ * (nr * (1 - tc_));
    return r;
  }
  // For vectors that must lie in the contact plane (shear forces): also drop round-off.
  Vec3 apply_in_plane(const Vec3& v) const {
    Vec3 r = apply(v);
    return r - n_ * dot(r, n_);
  }

 private:
  Vec3 n_, k_;
  double c_ = 1, inv_1pc_ = 0.5, tc_ = 1, ts_ = 0;
};

}  // namespace furrow::dem::detail
