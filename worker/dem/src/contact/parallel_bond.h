#pragma once
// PFC "linearpbond" bond part (Potyondy & Cundall 2004; PHYSICS.md section 2), incremental:
//   F_n <- F_n + kn-bar A-bar dU_n (tension positive),  F_s <- F_s - ks-bar A-bar dU_s,
//   M_t <- M_t - ks-bar J-bar dtheta_t,                 M_b <- M_b - kn-bar I-bar dtheta_b,
//   force on 2: -F_n n + F_s; moment on 2: M_t + M_b.
//   sigma = F_n/A + mcf |M_b| R/I,  tau = |F_s|/A + mcf |M_t| R/J,
//   tensile break if sigma >= sigma_c, else shear break if tau >= c - min(F_n/A, sigma_c) tan phi.
#include <cmath>

#include "contact/frame.h"
#include "core/state.h"

namespace furrow::dem::detail {

struct BondOut {
  Vec3 force, moment;  // on piece 2
};

// Updates `b` (carried into the current frame by `rot`); on breakage sets the state and
// returns zero load (the bond's stored force is released at once).
inline BondOut bond_update(Bond& b, const FrameRotation& rot, const Vec3& n, double vn,
                           const Vec3& vs, const Vec3& dtheta, double dt) {
  BondOut o;
  const Vec3 dth_t = n * dot(dtheta, n);
  const Vec3 dth_b = dtheta - dth_t;
  b.fn += b.kn_a * vn * dt;
  b.fs = rot.apply_in_plane(b.fs) - vs * (b.ks_a * dt);
  b.mt = rot.apply(b.mt);
  b.mt = n * dot(b.mt, n) - dth_t * b.ks_j;
  b.mb = rot.apply_in_plane(b.mb) - dth_b * b.kn_i;
  const double sigma_n = b.fn / b.area;
  const double sigma = sigma_n + b.mcf * norm(b.mb) * b.radius / b.inertia;
  const double tau = norm(b.fs) / b.area + b.mcf * norm(b.mt) * b.radius / b.polar;
  const double tau_c = b.cohesion_pa - std::fmin(sigma_n, b.tensile_pa) * b.tan_phi;
  if (sigma >= b.tensile_pa) {
    b.state = 1;
  } else if (tau >= tau_c) {
    b.state = 2;
  }
  if (b.state != 3) {
    b.fn = 0;
    b.fs = b.mt = b.mb = Vec3{};
    return o;
  }
  o.force = b.fs - n * b.fn;
  o.moment = b.mt + b.mb;
  return o;
}

inline double bond_strain_energy(const Bond& b) {
  if (b.state != 3) return 0;
  return 0.5 * (b.fn * b.fn / b.kn_a + dot(b.fs, b.fs) / b.ks_a + dot(b.mt, b.mt) / b.ks_j +
                dot(b.mb, b.mb) / b.kn_i);
}

}  // namespace furrow::dem::detail
