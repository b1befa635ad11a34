#pragma once
// Rolling resistance, Ai et al. (2011) type C (elastic-plastic spring-dashpot; PHYSICS.md
// section 3). Relative rolling rotation increment dtheta_b (bending part of (w2 - w1) dt):
//   M^k <- M^k - k_r dtheta_b, |M^k| <= mu_r R_r F_n^l,  k_r = 2.25 kn mu_r^2 R_r^2,
//   M^d = -C_r dtheta_b/dt while |M^k| < M_max, 0 at full mobilisation (f = 0),
//   C_r = eta_r 2 sqrt(I_r k_r).  Moment on piece 2: M^k + M^d.
#include <cmath>

#include "furrow/dem/vec3.h"

namespace furrow::dem::detail {

struct RollingLaw {
  double kr = 0, mmax_per_fn = 0, cr = 0;
};

// r_r: effective rolling radius; i_r: effective rolling inertia (kg m^2).
inline RollingLaw make_rolling_law(double mu_r, double eta_r, double kn, double r_r, double i_r) {
  RollingLaw l;
  l.kr = 2.25 * kn * mu_r * mu_r * r_r * r_r;
  l.mmax_per_fn = mu_r * r_r;
  l.cr = eta_r * 2 * std::sqrt(i_r * l.kr);
  return l;
}

// `mk` holds the carried spring moment on entry (already rotated), the new one on exit.
inline Vec3 rolling_moment(const RollingLaw& l, double fn_linear, const Vec3& n,
                           const Vec3& dtheta, Vec3& mk, double dt) {
  const Vec3 dth_b = dtheta - n * dot(dtheta, n);
  mk = mk - n * dot(mk, n) - dth_b * l.kr;
  const double mmax = l.mmax_per_fn * (fn_linear > 0 ? fn_linear : 0.0);
  const double m2 = dot(mk, mk);
  if (m2 >= mmax * mmax) {
    mk = m2 > 0 ? mk * (mmax / std::sqrt(m2)) : Vec3{};
    return mk;
  }
  return mk - dth_b * (l.cr / dt);
}

}  // namespace furrow::dem::detail
