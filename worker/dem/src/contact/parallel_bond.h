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

// A bond's constants, as the law reads them (Bond holds the same; the contact pass gathers them
// into lanes).
struct BondConsts {
  double kn_a, ks_a, kn_i, ks_j;            // kn-bar A-bar, ks-bar A-bar, kn-bar I-bar, ks-bar J-bar
  double area, radius, inertia, polar;      // A-bar, R-bar, I-bar, J-bar
  double tensile, cohesion, tan_phi, mcf;   // sigma_c, c, tan phi-bar, beta-bar
};

// The law for one step on the carried load (fn, fs, mt, mb), carried into the current frame by
// `rot`: returns 0 while intact, 1 for a tensile break, 2 for a shear break (the caller releases
// a broken bond's load). Branch-free (selects only), so that the contact pass can run it in SIMD
// lanes and give the same bits as one lane alone. The min is a select, not std::fmin (which does
// not vectorise): the two differ only for a NaN second operand, and sigma_c is a finite strength.
[[gnu::always_inline]] inline double bond_step(double& fn, Vec3& fs, Vec3& mt, Vec3& mb,
                                               const BondConsts& k, const FrameRotation& rot,
                                               const Vec3& n, double vn, const Vec3& vs,
                                               const Vec3& dtheta, double dt) {
  const Vec3 dth_t = n * dot(dtheta, n);
  const Vec3 dth_b = dtheta - dth_t;
  fn += k.kn_a * vn * dt;
  fs = rot.apply_in_plane(fs) - vs * (k.ks_a * dt);
  mt = rot.apply(mt);
  mt = n * dot(mt, n) - dth_t * k.ks_j;
  mb = rot.apply_in_plane(mb) - dth_b * k.kn_i;
  const double sigma_n = fn / k.area;
  const double sigma = sigma_n + k.mcf * norm(mb) * k.radius / k.inertia;
  const double tau = norm(fs) / k.area + k.mcf * norm(mt) * k.radius / k.polar;
  const double sigma_min = sigma_n < k.tensile ? sigma_n : k.tensile;
  const double tau_c = k.cohesion - sigma_min * k.tan_phi;
  return sigma >= k.tensile ? 1.0 : (tau >= tau_c ? 2.0 : 0.0);
}

inline BondConsts bond_consts(const Bond& b) {
  return {b.kn_a, b.ks_a, b.kn_i, b.ks_j, b.area, b.radius, b.inertia, b.polar,
          b.tensile_pa, b.cohesion_pa, b.tan_phi, b.mcf};
}

// Updates `b` (carried into the current frame by `rot`); on breakage sets the state and
// returns zero load (the bond's stored force is released at once).
inline BondOut bond_update(Bond& b, const FrameRotation& rot, const Vec3& n, double vn,
                           const Vec3& vs, const Vec3& dtheta, double dt) {
  BondOut o;
  const double broke = bond_step(b.fn, b.fs, b.mt, b.mb, bond_consts(b), rot, n, vn, vs, dtheta, dt);
  if (broke != 0) {
    b.state = broke == 1 ? 1 : 2;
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
