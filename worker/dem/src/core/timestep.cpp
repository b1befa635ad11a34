// Critical timestep from the stiffest springs (PHYSICS.md section 5), per ball:
//   k_tran = sum_c [max(kn, ks) f_d + max(kn-bar A, ks-bar A)]
//   k_rot  = sum_c [(ks f_d + ks-bar A) R_i^2 + max(kn-bar I, ks-bar J) + k_r]
//   dt_crit = min_i min(sqrt(m_i/k_tran), sqrt(I_i/k_rot)),  dt = safety * dt_crit,
// with the dashpot factor f_d = 1/(sqrt(1 + beta^2) - beta)^2, beta = max(beta_n, beta_s).
// Contacts are those touching (or bonded) at the rebuild; every ball counts at least one
// contact of the stiffest kind it can meet (ball-ball of its own size or a wall), so that a
// loose or falling ball does not leave the step unbounded.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/state.h"

namespace furrow::dem::detail {
namespace {

double dashpot_factor(const LinearContactParams& c, double rate_per_m_s) {
  (void)rate_per_m_s;
  const double b = std::max(c.normal_damping_ratio, c.shear_damping_ratio);
  const double d = std::sqrt(1 + b * b) - b;
  return 1.0 / (d * d);
}

// Stiffness pair q adds to its particles: translation t (both), rotation rot_i and rot_j.
struct PairStiffness {
  double t = 0, rot_i = 0, rot_j = 0;
};

}  // namespace

void Impl::estimate_timestep() {
  const std::size_t n = p.size();
  const LinearContactParams& bb = params.ball_ball;
  const double mu_r = params.rolling.coefficient;
  const double f_bb = dashpot_factor(bb, params.rate_damping_per_m_s);
  auto pair_k = [&](std::size_t q) {
    PairStiffness k;
    const std::uint32_t i = pairs.i[q], j = pairs.j[q];
    const Vec3 d = load3(p.pos, j) - load3(p.pos, i);
    const double ri = p.radius[i], rj = p.radius[j], rs = ri + rj;
    const std::int32_t b = pairs.bond[q];
    const bool bonded = b >= 0 && bonds[b].state == 3;
    const bool touching = dot(d, d) < rs * rs;
    if (!touching && !bonded) return k;
    if (touching) {
      const double rmin = std::min(ri, rj);
      const double kn = std::numbers::pi * bb.effective_modulus_pa * rmin * rmin / rs;
      const double ks = kn / bb.stiffness_ratio;
      k.t += std::max(kn, ks) * f_bb;
      k.rot_i += ks * f_bb * ri * ri;
      k.rot_j += ks * f_bb * rj * rj;
      if (mu_r > 0) {
        const double rr = ri * rj / rs, k_roll = 2.25 * kn * mu_r * mu_r * rr * rr;
        k.rot_i += k_roll;
        k.rot_j += k_roll;
      }
    }
    if (bonded) {
      const Bond& bd = bonds[b];
      k.t += std::max(bd.kn_a, bd.ks_a);
      const double kb = std::max(bd.kn_i, bd.ks_j);
      k.rot_i += bd.ks_a * ri * ri + kb;
      k.rot_j += bd.ks_a * rj * rj + kb;
    }
    return k;
  };
  double crit = std::numeric_limits<double>::infinity();
  const std::int64_t sn = static_cast<std::int64_t>(n);
  // Per particle, in a fixed order (its own pairs, the pairs where it is the second piece, its
  // wall candidates): parallel and the same for any thread count. A pair is evaluated from both
  // sides (twice), which costs less than a serial pass.
#pragma omp parallel for schedule(static) reduction(min : crit)
  for (std::int64_t si = 0; si < sn; ++si) {
    const std::size_t i = static_cast<std::size_t>(si);
    double kt = 0, kr = 0;
    for (std::uint32_t q = pairs.first[i]; q < pairs.first[i + 1]; ++q) {
      const PairStiffness k = pair_k(q);
      kt += k.t;
      kr += k.rot_i;
    }
    for (std::uint32_t s = pairs.second_start[i]; s < pairs.second_start[i + 1]; ++s) {
      const PairStiffness k = pair_k(pairs.second_pair[s]);
      kt += k.t;
      kr += k.rot_j;
    }
    const double r = p.radius[i];
    for (std::uint32_t c = wc.first[i]; c < wc.first[i + 1]; ++c) {
      const LinearContactParams& m = walls[wc.wall[c]].material;
      const double fw = dashpot_factor(m, params.rate_damping_per_m_s);
      const double kn = std::numbers::pi * m.effective_modulus_pa * r, ks = kn / m.stiffness_ratio;
      for (int k = 0; k < kWallSlots; ++k) {
        if (!wc.slots[c * kWallSlots + k].used) continue;
        kt += std::max(kn, ks) * fw;
        kr += ks * fw * r * r + (mu_r > 0 ? 2.25 * kn * mu_r * mu_r * r * r : 0.0);
      }
    }
    // floor: one contact of the stiffest kind this ball can meet
    double ft =
        std::max(std::numbers::pi * bb.effective_modulus_pa * r / 2,
                 1.0 / bb.stiffness_ratio * std::numbers::pi * bb.effective_modulus_pa * r / 2) *
        f_bb;
    double fr =
        std::numbers::pi * bb.effective_modulus_pa * r / 2 / bb.stiffness_ratio * f_bb * r * r;
    for (std::size_t w = 0; w <= walls.size(); ++w) {
      const LinearContactParams& m = w < walls.size() ? walls[w].material : params.ball_wall;
      const double fw = dashpot_factor(m, params.rate_damping_per_m_s);
      const double kn = std::numbers::pi * m.effective_modulus_pa * r, ks = kn / m.stiffness_ratio;
      ft = std::max(ft, std::max(kn, ks) * fw);
      fr = std::max(fr, ks * fw * r * r);
    }
    const double m = p.mass[i], inertia = 1.0 / p.inv_inertia[i];
    crit = std::min(crit, std::sqrt(m / std::max(kt, ft)));
    crit = std::min(crit, std::sqrt(inertia / std::max(kr, fr)));
  }
  if (!std::isfinite(crit)) crit = 1e-4;  // no particles: the step is irrelevant
  stats.critical_timestep = crit;
  dt = params.fixed_timestep_s > 0 ? params.fixed_timestep_s : params.timestep_safety * crit;
  stats.timestep = dt;
}

double Impl::skin() const {
  double rmin = std::numeric_limits<double>::infinity();
  for (double r : p.radius) rmin = std::min(rmin, r);
  return std::isfinite(rmin) ? params.skin_fraction * rmin : 0.0;
}

}  // namespace furrow::dem::detail
